"""Morton (z-order) keys of integer cube coordinates, in torch.

Bit order follows O-CNN: in every 3-bit group x is the most significant bit and z the least,
so the 8 children of a node, keys `8 * parent + c` for c = 0..7, have offsets
(c >> 2 & 1, c >> 1 & 1, c & 1) in (x, y, z), x outermost and z fastest like the scene grids.
"""

from __future__ import annotations

import torch

MAX_DEPTH = 7  # bits per axis; keys use 3 * depth bits, batch indices sit above them


def encode(coord: torch.Tensor, depth: int) -> torch.Tensor:
    """Keys int64 [N] of integer coordinates int64 [N, 3] in [0, 2^depth)."""
    _check_depth(depth)
    return (_spread(coord[:, 0]) << 2) | (_spread(coord[:, 1]) << 1) | _spread(coord[:, 2])


def _spread(v: torch.Tensor) -> torch.Tensor:
    """int64 [N] with bit i of v (< 2^10) moved to bit 3i (the classic magic-number bit interleave)."""
    v = (v | (v << 16)) & 0x030000FF
    v = (v | (v << 8)) & 0x0300F00F
    v = (v | (v << 4)) & 0x030C30C3
    return (v | (v << 2)) & 0x09249249


def decode(key: torch.Tensor, depth: int) -> torch.Tensor:
    """Integer coordinates int64 [N, 3] of keys int64 [N] (the inverse of `encode`)."""
    _check_depth(depth)
    coord = torch.zeros(key.shape[0], 3, dtype=torch.int64, device=key.device)
    for bit in range(depth):
        for axis in range(3):
            coord[:, axis] |= ((key >> (3 * bit + 2 - axis)) & 1) << bit
    return coord


def batch_key(key: torch.Tensor, batch: torch.Tensor, depth: int) -> torch.Tensor:
    """Keys int64 [N] unique across a batch: the batch index int64 [N] above the 3 * depth key bits.

    Sorted by (batch, key) order, the octree order of every level.
    """
    return (batch << (3 * depth)) | key


def child_offsets(device: torch.device | str | None = None) -> torch.Tensor:
    """int64 [8, 3]: the (x, y, z) offset of child c (key `8 * parent + c`) from twice its parent's coordinate."""
    c = torch.arange(8, device=device)
    return torch.stack([(c >> 2) & 1, (c >> 1) & 1, c & 1], dim=1)


def _check_depth(depth: int) -> None:
    if not 0 <= depth <= MAX_DEPTH:
        raise ValueError(f"octree depth must be in 0..{MAX_DEPTH}, got {depth}")
