"""Pictures: bird's-eye views of scans and semantic voxel grids (matplotlib, Agg)."""
