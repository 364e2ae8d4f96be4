"""Conditions for completion from a LiDAR scan: the reference split grid and its known-cell mask.

Modes: `occupied` (the paper): known = coarse cells holding a hit, reference +1 there.
`tristate`: known = hit cells (+1) and ray-carved free cells (-1); cells no ray reached stay unknown.
"""

from __future__ import annotations

import numpy as np
import torch

from olsd_ros.grid.carving import OCCUPIED, UNKNOWN, coarse_tri_state_of_scan
from olsd_ros.grid.voxelize import coarse_occupancy, occupancy
from olsd_ros.models_dir import MASK_MODES
from olsd_ros.spec import SceneSpec


def check_mode(mode: str) -> str:
    if mode not in MASK_MODES:
        raise ValueError(f"unknown mask mode {mode!r}; choose one of {MASK_MODES}")
    return mode


def condition_from_state(coarse_state: np.ndarray, mode: str = "occupied") -> tuple[torch.Tensor, torch.Tensor]:
    """uint8 [X, Y, Z] of {UNKNOWN, FREE, OCCUPIED} -> (x_ref, mask), float32 [1, 1, X, Y, Z] each.

    x_ref is +1 on occupied cells and -1 elsewhere; mask is 1 on the known cells of `mode`.
    """
    check_mode(mode)
    state = torch.from_numpy(np.ascontiguousarray(coarse_state))[None, None]
    x_ref = torch.where(state == OCCUPIED, 1.0, -1.0)
    known = state == OCCUPIED if mode == "occupied" else state != UNKNOWN
    return x_ref, known.float()


def scan_condition(points: np.ndarray, spec: SceneSpec, mode: str = "occupied", max_range: float = 80.0,
                   voxel_version: str = "1.1") -> tuple[torch.Tensor, torch.Tensor]:
    """Points [N, >=3] (sensor frame, m) -> (x_ref, mask) [1, 1, *spec.coarse]; `tristate` also carves rays."""
    check_mode(mode)
    if mode == "tristate":
        state = coarse_tri_state_of_scan(points, spec, max_range, voxel_version)
    else:
        occ = coarse_occupancy(occupancy(points, spec, voxel_version), spec)
        state = np.where(occ, OCCUPIED, UNKNOWN).astype(np.uint8)
    return condition_from_state(state, mode)
