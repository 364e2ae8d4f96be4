"""Observation is law: what the scan saw overrides what the models say, voxel by voxel.

Given the scan's fine tri-state (hits OCCUPIED, carved FREE, the rest UNKNOWN) and, where known, the label of
each hit voxel, a predicted grid keeps its values only where the scan saw nothing: carved voxels become empty,
labeled hits take their label, and unlabeled hits the model left empty take the most common class of their
labeled 3x3x3 neighbours (grown round by round, up to `reach` voxels), else the prediction's most common
class. The model chooses the class of a geometry-only hit; it never chooses whether it is occupied.
"""

from __future__ import annotations

import numpy as np
import torch

from olsd_ros.grid.carving import FREE, OCCUPIED
from olsd_ros.taxonomy import IGNORE

FALLBACK_CLASS = 1


_OFFSETS = torch.stack(torch.meshgrid(*[torch.arange(-1, 2)] * 3, indexing="ij"), dim=-1).reshape(-1, 3)


def _grow_labels(grid: torch.Tensor, holes: torch.Tensor, reach: int) -> torch.Tensor:
    """uint8 [S, X, Y, Z] with each hole voxel set to the most common label among its 3x3x3 neighbours (holes
    filled in one round count in the next; up to `reach` rounds), 0 where no label is that close. Works on the
    hole voxels only: cost grows with their number, not the grid's."""
    filled = torch.zeros_like(grid)
    size = torch.tensor(grid.shape[1:], device=grid.device)
    offsets = _OFFSETS.to(grid.device)
    num_classes = int(grid[grid != IGNORE].max()) + 1 if (grid != IGNORE).any() else 1
    for s in range(grid.shape[0]):
        labels = torch.where(grid[s] == IGNORE, torch.zeros_like(grid[s]), grid[s])
        todo = holes[s].nonzero()
        for _ in range(reach):
            if not len(todo) or num_classes < 2:
                break
            nb = todo[:, None, :] + offsets[None]
            inside = ((nb >= 0) & (nb < size)).all(-1)
            nb = nb.clamp(min=torch.zeros_like(size), max=size - 1)
            vals = torch.where(inside, labels[nb[..., 0], nb[..., 1], nb[..., 2]], 0).long()
            votes = torch.nn.functional.one_hot(vals, num_classes)[..., 1:].sum(1)  # [H, C-1], empty not voting
            best = votes.argmax(1).to(torch.uint8) + 1
            take = votes.max(1).values > 0
            hit = todo[take]
            filled[s, hit[:, 0], hit[:, 1], hit[:, 2]] = best[take]
            labels[hit[:, 0], hit[:, 1], hit[:, 2]] = best[take]
            todo = todo[~take]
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


def fill_unseen(grids: torch.Tensor, state: np.ndarray, other: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
    """(grids uint8 [S, X, Y, Z] with every voxel that is empty there, not carved (state uint8 [X, Y, Z] not FREE)
    and occupied in `other` uint8 [X, Y, Z] (another completion of the same scan, learning ids) given other's
    class, the bool [S, X, Y, Z] mask of those voxels); occupied voxels and carved ones are left as they are, so
    the observation still holds."""
    st = torch.from_numpy(np.ascontiguousarray(state)).to(grids.device)
    extra = torch.from_numpy(np.ascontiguousarray(other)).to(grids.device)
    filled = (grids == 0) & (st != FREE) & (extra != 0)
    return torch.where(filled, extra, grids), filled
