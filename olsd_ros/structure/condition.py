"""The scan's coarse evidence as condition channels of stage 1: float32 [C, cx, cy, cz] per scan.

Channels (`FEATURES`, in this order), all in about [-1, 1.5]:
  hit, free, unknown   one-hot coarse tri-state (`coarse_tri_state` of the projective fine carving with
                       neighbour reach FEATURE_REACH, the carving the shipped model was trained on)
  points               log(1 + points in the cell) / log(1 + 256)
  fill, fill_low       share of the cell's voxels holding a point; the same over its lower half of z layers
  column_min/max       lowest / highest hit voxel of the cell's column (x, y), as a share of the grid height;
                       -1 where the column holds no hit (repeated along z)
  height               the cell's own z as a share of the grid height (where it sits relative to the columns)
A dropped condition (condition dropout in training, unconditional sampling) is all zeros.
"""

from __future__ import annotations

import numpy as np

from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.spec import SceneSpec

FEATURE_REACH = 0
FEATURES = ("hit", "free", "unknown", "points", "fill", "fill_low", "column_min", "column_max", "height")


def _column_extremes(occ: np.ndarray, spec: SceneSpec) -> tuple[np.ndarray, np.ndarray]:
    """Lowest and highest hit z (share of the grid height, voxel centres) per coarse column [cx, cy]; -1 if none."""
    (cx, cy, _), (fx, fy, _) = spec.coarse, spec.coarse_factor
    z_hit = occ.reshape(cx, fx, cy, fy, spec.grid[2]).any(axis=(1, 3))  # [cx, cy, Z]
    seen = z_hit.any(axis=-1)
    z = (np.arange(spec.grid[2]) + 0.5) / spec.grid[2]
    low = np.where(seen, z[np.argmax(z_hit, axis=-1)], -1.0)
    high = np.where(seen, z[spec.grid[2] - 1 - np.argmax(z_hit[..., ::-1], axis=-1)], -1.0)
    return low, high


def coarse_state_of_scan(points: np.ndarray, spec: SceneSpec, max_range: float = 80.0,
                         margin: str = "voxel") -> np.ndarray:
    """uint8 [cx, cy, cz] coarse tri-state of the scan features (and of stage 1's blending); margin: the
    carving rule (grid.carving.MARGINS)."""
    fine = carving.fine_tri_states(points, spec, max_range, (FEATURE_REACH,), margin=margin)[0]
    return carving.coarse_tri_state(fine, spec)


def scan_features(points: np.ndarray, spec: SceneSpec, max_range: float = 80.0,
                  coarse_state: np.ndarray | None = None, margin: str = "voxel") -> np.ndarray:
    """float32 [len(FEATURES), cx, cy, cz] of points [N, >=3] (sensor frame, m; finite, within max_range).

    coarse_state: uint8 [cx, cy, cz] tri-state if already carved (saves the carving); else carved with `margin`.
    """
    idx, _ = vz.voxel_indices(points, spec)
    if coarse_state is None:
        coarse_state = coarse_state_of_scan(points, spec, max_range, margin)
    state = coarse_state
    (cx, cy, cz), (fx, fy, fz) = spec.coarse, spec.coarse_factor
    cells = idx // np.asarray(spec.coarse_factor)
    counts = np.bincount(vz.linear_index(cells, spec.coarse), minlength=cx * cy * cz).reshape(spec.coarse)
    occ = np.zeros(spec.grid, dtype=bool)
    occ[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    low_layers = max(fz // 2, 1)
    fill = vz.block_count(occ, spec.coarse_factor) / (fx * fy * fz)
    fill_low = vz.block_count(occ.reshape(-1, fz)[:, :low_layers].reshape(*spec.grid[:2], cz * low_layers),
                              (fx, fy, low_layers)) / (fx * fy * low_layers)
    low, high = _column_extremes(occ, spec)
    height = (np.arange(cz) + 0.5) / cz
    out = np.stack([
        state == carving.OCCUPIED,
        state == carving.FREE,
        state == carving.UNKNOWN,
        np.log1p(counts) / np.log1p(256.0),
        fill,
        fill_low,
        np.broadcast_to(low[..., None], spec.coarse),
        np.broadcast_to(high[..., None], spec.coarse),
        np.broadcast_to(height, spec.coarse),
    ]).astype(np.float32)
    return out
