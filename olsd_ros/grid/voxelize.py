"""Points (sensor frame, m) -> occupancy and semantic grids of a SceneSpec. Vectorized numpy.

`voxel_version="1.0"` reproduces SemanticKITTI voxel data v1.0, whose content sits one voxel
higher in z than a plain voxelization (layer 0 empty, top layer dropped); "1.1" is plain.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial

import numpy as np

from olsd_ros.errors import DataFormatError
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE

VOXEL_VERSIONS = ("1.0", "1.1")


def check_points(points: np.ndarray, source: str = "points") -> np.ndarray:
    """float64 [N, 3] copy of the x, y, z columns of a real numeric [N, >=3]; DataFormatError otherwise."""
    try:
        points = np.asarray(points)
    except ValueError:
        raise DataFormatError(f"{source}: not a rectangular array; pass [N, >=3] x, y, z numbers") from None
    if points.ndim != 2 or points.shape[1] < 3:
        raise DataFormatError(f"{source}: expected [N, >=3] x, y, z, got shape {points.shape}")
    if not (np.issubdtype(points.dtype, np.integer) or np.issubdtype(points.dtype, np.floating)):
        raise DataFormatError(f"{source}: x, y, z must be integers or floats, got dtype {points.dtype}")
    return points[:, :3].astype(np.float64)


def check_labels(labels: np.ndarray, n: int) -> np.ndarray:
    """int64 [n] learning ids (integers in 0..255, one per point); DataFormatError otherwise."""
    labels = np.asarray(labels)
    if labels.ndim != 1 or len(labels) != n:
        raise DataFormatError(f"labels: expected [{n}] (one per point), got shape {labels.shape}")
    if labels.dtype == bool or not np.issubdtype(labels.dtype, np.integer):
        raise DataFormatError(f"labels: learning ids must be integers, got dtype {labels.dtype}")
    if n and (labels.min() < 0 or labels.max() > IGNORE):
        raise DataFormatError(f"labels: learning ids must be in 0..{IGNORE}, got {labels.min()}..{labels.max()}")
    return labels.astype(np.int64)


def voxel_indices(points: np.ndarray, spec: SceneSpec, voxel_version: str = "1.1") -> tuple[np.ndarray, np.ndarray]:
    """Integer voxel indices int64 [M, 3] of the points inside the volume, and the bool [N] keep mask.

    Non-finite points are dropped (never raise). The v1.0 shift moves the indices of points inside
    the plain volume up one in z (so layer 0 stays empty and the top layer falls out).
    """
    if voxel_version not in VOXEL_VERSIONS:
        raise DataFormatError(f"voxel_version must be one of {VOXEL_VERSIONS}, got {voxel_version!r}")
    xyz = check_points(points)
    with np.errstate(invalid="ignore", over="ignore"):  # huge coordinates -> inf -> dropped below
        idx = np.floor((xyz - spec.lower) / spec.voxel_size)
    finite = np.isfinite(idx).all(axis=1)
    keep = finite.copy()
    keep[finite] = ((idx[finite] >= 0) & (idx[finite] < np.asarray(spec.grid))).all(axis=1)
    idx = idx[keep].astype(np.int64)
    if voxel_version == "1.0":
        idx[:, 2] += 1
        top = idx[:, 2] < spec.grid[2]
        keep[np.flatnonzero(keep)[~top]] = False
        idx = idx[top]
    return idx, keep


def linear_index(idx: np.ndarray, shape: tuple[int, int, int]) -> np.ndarray:
    """x-outermost, z-fastest linear index of int [M, 3]."""
    return (idx[:, 0] * shape[1] + idx[:, 1]) * shape[2] + idx[:, 2]


def occupancy(points: np.ndarray, spec: SceneSpec, voxel_version: str = "1.1") -> np.ndarray:
    """bool [X, Y, Z]: voxels holding at least one point."""
    idx, _ = voxel_indices(points, spec, voxel_version)
    grid = np.zeros(int(np.prod(spec.grid)), dtype=bool)
    grid[linear_index(idx, spec.grid)] = True
    return grid.reshape(spec.grid)


def semantic_grid(points: np.ndarray, learning_labels: np.ndarray, spec: SceneSpec,
                  voxel_version: str = "1.1") -> np.ndarray:
    """uint8 [X, Y, Z] learning ids: the majority label of each voxel's points (0 = empty).

    Unlabeled points (id 0) do not vote; a voxel hit only by unlabeled points is IGNORE (255), and
    IGNORE-labelled points vote like any other id. Ties go to the smaller id. Labels: integers 0..255.
    """
    idx, keep = voxel_indices(points, spec, voxel_version)
    lab = check_labels(learning_labels, len(keep))[keep]
    lin = linear_index(idx, spec.grid)
    size = int(np.prod(spec.grid))
    grid = np.zeros(size, dtype=np.uint8)
    grid[lin] = IGNORE
    voting = lab > 0
    if voting.any():
        keys, counts = np.unique(lin[voting] * 256 + lab[voting], return_counts=True)
        vox, cls = keys // 256, keys % 256
        # sort by voxel, then count descending, then class ascending; take the first row per voxel
        order = np.lexsort((cls, -counts, vox))
        vox, cls = vox[order], cls[order]
        first = np.r_[True, vox[1:] != vox[:-1]]
        grid[vox[first]] = cls[first]
    return grid.reshape(spec.grid)


def _block_reduce(grid: np.ndarray, factor: tuple[int, int, int], reduce: Callable[..., np.ndarray]) -> np.ndarray:
    """reduce(..., axis=k) over the blocks of `factor` voxels, x first (the outermost axis: each pass reads
    contiguous rows, ~50x faster than one reduction over the axes (1, 3, 5) of a 6-d reshape)."""
    x, y, z = grid.shape
    fx, fy, fz = factor
    g = reduce(grid.reshape(x // fx, fx, y * z), axis=1).reshape(x // fx, y // fy, fy, z)
    g = reduce(g, axis=2).reshape(x // fx, y // fy, z // fz, fz)
    return reduce(g, axis=3)


def block_any(grid: np.ndarray, factor: tuple[int, int, int]) -> np.ndarray:
    """bool [X/fx, Y/fy, Z/fz]: True where any voxel of the block is True."""
    return _block_reduce(np.asarray(grid, dtype=bool), factor, np.max)


def block_max(grid: np.ndarray, factor: tuple[int, int, int]) -> np.ndarray:
    """[X/fx, Y/fy, Z/fz]: the largest value of each block of `factor` voxels."""
    return _block_reduce(grid, factor, np.max)


def block_count(grid: np.ndarray, factor: tuple[int, int, int]) -> np.ndarray:
    """int32 [X/fx, Y/fy, Z/fz]: the True voxels of each block of bool grid [X, Y, Z]."""
    return _block_reduce(np.asarray(grid, dtype=bool), factor, partial(np.sum, dtype=np.int32))


def coarse_occupancy(occ: np.ndarray, spec: SceneSpec) -> np.ndarray:
    """bool [32, 32, 16]: the split grid (octree depth-5 non-empty flags) of a fine occupancy."""
    if occ.shape != spec.grid:
        raise DataFormatError(f"occupancy shape {occ.shape} does not match the {spec.name} grid {spec.grid}")
    return block_any(occ, spec.coarse_factor)


def grid_structure(grid: np.ndarray, spec: SceneSpec) -> np.ndarray:
    """bool [32, 32, 16]: the split grid of semantic grid uint8 [X, Y, Z]'s occupied voxels (not empty, not
    ignore)."""
    return coarse_occupancy((grid != 0) & (grid != IGNORE), spec)


def cell_voxels(cells: np.ndarray, spec: SceneSpec) -> np.ndarray:
    """bool [X, Y, Z]: the voxels of the coarse cells set in cells bool [cx, cy, cz] (coarse_occupancy's inverse
    for whole cells)."""
    inside = np.asarray(cells, dtype=bool)
    for axis, factor in enumerate(spec.coarse_factor):
        inside = np.repeat(inside, factor, axis=axis)
    return inside
