"""Small SemanticKITTI-layout ground-truth sequences for fast model tests (voxels/*.label only)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from olsd_ros.data import semantickitti as sk
from olsd_ros.spec import KITTI

GRID = (256, 256, 32)


def toy_grid(rng: np.random.Generator, extent: int = 64) -> np.ndarray:
    """uint16 raw ids [256, 256, 32]: road and sidewalk ground in an `extent`-voxel square, cars and buildings."""
    grid = np.zeros(GRID, dtype=np.uint16)
    z0 = 9
    grid[:extent, 100:100 + extent, z0] = 40
    side = 100 + int(rng.integers(extent // 3, extent // 2))
    grid[:extent, side:side + 6, z0] = 48
    for _ in range(int(rng.integers(2, 5))):
        x, y = int(rng.integers(0, extent - 20)), int(rng.integers(100, 100 + extent - 10))
        grid[x:x + 20, y:y + 8, z0 + 1:z0 + 1 + int(rng.integers(4, 12))] = 50
    for _ in range(int(rng.integers(1, 4))):
        x, y = int(rng.integers(0, extent - 22)), int(rng.integers(100, 100 + extent - 10))
        grid[x:x + 22, y:y + 9, z0 + 1:z0 + 8] = 10
    return grid


def toy_scan(grid: np.ndarray, rng: np.random.Generator, keep: float = 0.5) -> np.ndarray:
    """float32 [N, 4] x, y, z, intensity: points near the centres of a random `keep` share of the top surface
    voxels (occupied, empty above) of a toy grid, in the kitti sensor frame."""
    occ = grid > 0
    top = occ & ~np.concatenate([occ[..., 1:], np.zeros_like(occ[..., :1])], axis=-1)
    idx = np.argwhere(top)
    idx = idx[rng.random(len(idx)) < keep]
    xyz = KITTI.voxel_centers(idx) + rng.uniform(-0.05, 0.05, (len(idx), 3)).astype(np.float32)
    return np.concatenate([xyz, rng.random((len(idx), 1), dtype=np.float32)], axis=1)


def write_toy_sequences(root: Path, sequences: dict[str, int], seed: int = 0, scans: bool = False) -> Path:
    """Write `sequences` {name: frames} of toy ground truth under root/sequences (with `scans`, also a
    velodyne/*.bin scan of each ground-truth frame); returns root."""
    rng = np.random.default_rng(seed)
    for name, frames in sequences.items():
        for f in range(frames):
            grid = toy_grid(rng)
            sk.write_voxel_labels(root / "sequences" / name / "voxels" / f"{5 * f:06d}.label", grid)
            if scans:
                sk.write_scan(root / "sequences" / name / "velodyne" / f"{5 * f:06d}.bin", toy_scan(grid, rng))
    return root
