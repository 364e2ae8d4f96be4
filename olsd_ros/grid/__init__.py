"""Dense grids of a scene spec: voxelization, coarse structure grids, ray carving."""
