"""Octree and dual octree graph in torch (DESIGN section 3): the sparse representation of the VAE and diffusion."""

from olsd_ros.octree.dual_graph import NUM_EDGE_TYPES, SELF_EDGE, DualGraph, dual_graph
from olsd_ros.octree.octree import Octree, occupancy_pyramid
from olsd_ros.octree.sampling import SamplingMap, sampling_map

__all__ = ["NUM_EDGE_TYPES", "SELF_EDGE", "DualGraph", "Octree", "SamplingMap", "dual_graph", "occupancy_pyramid",
           "sampling_map"]
