"""The patch / graph VAE: semantic voxel grids <-> latents on the dual octree graph."""
