"""Observation is law: what the scan saw overrides what the models say, voxel by voxel.

Given the scan's fine tri-state (hits OCCUPIED, carved FREE, the rest UNKNOWN) and, where known, the label of
each hit voxel, a predicted grid keeps its values only where the scan saw nothing: carved voxels become empty,
labeled hits take their label, and unlabeled hits the model left empty take the class of the nearest labeled
voxel of the prediction (grown by 3x3x3 neighbourhoods, up to `reach` voxels), else the prediction's most
common class. The model chooses the class of a geometry-only hit; it never chooses whether it is occupied.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F

from olsd_ros.grid.carving import FREE, OCCUPIED
from olsd_ros.taxonomy import IGNORE

FALLBACK_CLASS = 1


def _grow_labels(grid: torch.Tensor, holes: torch.Tensor, reach: int) -> torch.Tensor:
    """uint8 [S, X, Y, Z] with each hole voxel set to a neighbouring label (largest id of the 3x3x3 neighbours
    holding one, repeated up to `reach` times), 0 where none is that close."""
    labels = grid.clone()
    labels[(labels == IGNORE)] = 0
    filled = torch.zeros_like(grid)
    todo = holes.clone()
    for _ in range(reach):
        if not todo.any():
            break
        grown = F.max_pool3d(labels[:, None].float(), 3, stride=1, padding=1)[:, 0].to(torch.uint8)
        take = todo & (grown > 0)
        filled[take] = grown[take]
        labels = torch.where(labels > 0, labels, grown)
        todo &= ~take
    return filled


def _common_class(grid: torch.Tensor) -> torch.Tensor:
    """uint8 [S]: the most common label (not 0 / IGNORE) of each grid [S, X, Y, Z], FALLBACK_CLASS if none."""
    out = []
    for g in grid:
        labeled = g[(g != 0) & (g != IGNORE)]
        out.append(int(torch.bincount(labeled.long()).argmax()) if labeled.numel() else FALLBACK_CLASS)
    return torch.tensor(out, dtype=torch.uint8, device=grid.device)


def enforce_observation(grids: torch.Tensor, state: np.ndarray, hit_labels: np.ndarray | None = None,
                        reach: int = 4) -> torch.Tensor:
    """grids uint8 [S, X, Y, Z] (learning ids) -> the same with the observation applied.

    state: uint8 [X, Y, Z] fine tri-state (FREE voxels are emptied; pass no FREE to pin hits only).
    hit_labels: uint8 [X, Y, Z] learning ids of hit voxels (0 or IGNORE: unlabeled), or None (geometry only).
    """
    st = torch.from_numpy(np.ascontiguousarray(state)).to(grids.device)
    hits, free = st == OCCUPIED, st == FREE
    out = torch.where(free & ~hits, torch.zeros_like(grids), grids)
    if hit_labels is not None:
        lab = torch.from_numpy(np.ascontiguousarray(hit_labels)).to(grids.device)
        labeled = hits & (lab != 0) & (lab != IGNORE)
        out = torch.where(labeled, lab, out)
    holes = hits & ((out == 0) | (out == IGNORE))
    if holes.any():
        grown = _grow_labels(out, holes, reach)
        fallback = _common_class(out)[:, None, None, None].expand_as(out)
        out = torch.where(holes, torch.where(grown > 0, grown, fallback), out)
    return out
