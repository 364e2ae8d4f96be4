"""Datasets of SemanticKITTI-layout sequences for training: ground-truth voxel frames.

Items are indexed by virtual index (see olsd_ros.train.sampler): item = v % len, and v seeds
the augmentation: a random mirror in y (which keeps driving scenes plausible) and, optionally, a
random crop in x, y whose offsets are multiples of `crop_align` voxels (keep it a multiple of the
octree's coarsest cells, 8 patches, so a crop's octree equals that part of the scene's octree).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from torch.utils.data import Dataset

from olsd_ros.data import semantickitti as sk
from olsd_ros.errors import DataFormatError
from olsd_ros.spec import SceneSpec


@dataclass(frozen=True)
class VoxelFrame:
    sequence: str
    frame: int
    label_path: Path


def scan_path(frame: VoxelFrame) -> Path:
    """`sequences/<seq>/velodyne/NNNNNN.bin` of a ground-truth frame."""
    return frame.label_path.parents[1] / "velodyne" / f"{frame.frame:06d}.bin"


def read_scene(path: str | Path, spec: SceneSpec) -> np.ndarray:
    """uint8 [X, Y, Z] learning ids of a SemanticKITTI voxel `.label` file (uint16 raw ids) of `spec`'s grid."""
    return spec.taxonomy.to_learning(sk.read_voxel_labels(path, spec.grid), str(path))


def list_voxel_frames(root: str | Path, sequences: list[str]) -> list[VoxelFrame]:
    """Every `sequences/<seq>/voxels/NNNNNN.label` under `root`, sorted; DataFormatError if none."""
    root = Path(root)
    frames = [VoxelFrame(seq, int(p.stem), p)
              for seq in sequences for p in sorted((root / "sequences" / seq / "voxels").glob("*.label"))]
    if not frames:
        raise DataFormatError(f"{root}: no voxels/*.label ground truth in sequences {sequences}; "
                              "make data with `olsd synth` or point data.root at SemanticKITTI")
    return frames


class SemanticGridDataset(Dataset):
    """Ground-truth semantic grids: uint8 learning ids [X, Y, Z] (0 = empty, 255 = ignore)."""

    def __init__(self, root: str | Path, sequences: list[str], spec: SceneSpec, augment: bool = True,
                 seed: int = 0, crop: tuple[int, int] | None = None) -> None:
        self.frames = list_voxel_frames(root, sequences)
        self.spec, self.augment, self.seed = spec, augment, seed
        self.crop_align = 8 * spec.patch[0]
        if crop is not None and any(c % self.crop_align or not 0 < c <= g for c, g in zip(crop, spec.grid[:2],
                                                                                           strict=True)):
            raise DataFormatError(f"crop {crop} must be multiples of {self.crop_align} voxels within {spec.grid[:2]}")
        self.crop = crop

    def __len__(self) -> int:
        return len(self.frames)

    def load(self, i: int) -> np.ndarray:
        return read_scene(self.frames[i].label_path, self.spec)

    def __getitem__(self, v: int) -> torch.Tensor:
        """uint8 [X, Y, Z] (or [cx, cy, Z] when cropping)."""
        grid = self.load(v % len(self.frames))
        rng = np.random.default_rng((self.seed, v))
        if self.augment and rng.random() < 0.5:
            grid = grid[:, ::-1]
        if self.crop is not None:
            (cx, cy), a = self.crop, self.crop_align
            x0 = a * int(rng.integers(0, (grid.shape[0] - cx) // a + 1))
            y0 = a * int(rng.integers(0, (grid.shape[1] - cy) // a + 1))
            grid = grid[x0:x0 + cx, y0:y0 + cy]
        return torch.from_numpy(np.ascontiguousarray(grid))
