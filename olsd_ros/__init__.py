"""olsd_ros: online semantic scene completion from LiDAR with octree latent semantic diffusion.

The core library (octree, nn, diffusion, pipeline, data, grid, synth, eval, viz) knows
nothing of ROS; `olsd_ros.node` and `olsd_ros.cli` are thin layers on top.
"""

__version__ = "0.1.0"
