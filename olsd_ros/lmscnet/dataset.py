"""(input, target) pairs of SemanticKITTI-layout sequences: the occupancy of each ground-truth frame's scan and
its voxel labels, as LMSCNet trains.

Input: bool [X, Y, Z], the voxelized `velodyne/NNNNNN.bin` scan (the same voxelization as at inference).
Target: uint8 [X, Y, Z] eval ids of `voxels/NNNNNN.label` (the official mapping: raw ids of class 0 other
than 0 become 255) with `.invalid` voxels set to 255, i.e. exactly the voxels the metric skips. Items are
indexed by virtual index (olsd_ros.train.sampler); v seeds a random mirror in y, as in SemanticGridDataset,
and, with `crop` (cx, cy), a random crop in x, y (the network is fully convolutional: crops train it cheaper).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch.utils.data import Dataset

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.ssc_dataset import VoxelFrame, list_voxel_frames, scan_path
from olsd_ros.errors import DataFormatError
from olsd_ros.eval.metrics import raw_to_eval
from olsd_ros.grid import voxelize as vz
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE


def target_grid(frame: VoxelFrame, spec: SceneSpec) -> np.ndarray:
    """uint8 [X, Y, Z] eval ids of a frame's voxel labels, 255 where not scored (ignore or `.invalid`)."""
    target = raw_to_eval(sk.read_voxel_labels(frame.label_path, spec.grid), spec.taxonomy)
    invalid = frame.label_path.with_suffix(".invalid")
    if invalid.is_file():
        target[sk.read_voxel_bits(invalid, spec.grid)] = IGNORE
    return target


class ScanCompletionDataset(Dataset):
    """Items (occupancy bool [X, Y, Z], target uint8 [X, Y, Z]) of the ground-truth frames of `sequences`."""

    def __init__(self, root: str | Path, sequences: list[str], spec: SceneSpec, augment: bool = True,
                 seed: int = 0, crop: tuple[int, int] | None = None) -> None:
        self.frames = list_voxel_frames(root, sequences)
        missing = [str(scan_path(f)) for f in self.frames if not scan_path(f).is_file()]
        if missing:
            raise DataFormatError(f"{len(missing)} ground-truth frame(s) without a scan, e.g. {missing[0]}; "
                                  "lmscnet trains on scans (velodyne/*.bin) with their voxels/*.label")
        if crop is not None and not all(0 < c <= g for c, g in zip(crop, spec.grid[:2], strict=True)):
            raise DataFormatError(f"crop {crop} must lie within the grid's {spec.grid[:2]}")
        self.spec, self.augment, self.seed, self.crop = spec, augment, seed, crop

    def __len__(self) -> int:
        return len(self.frames)

    def load(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        frame = self.frames[i]
        occupancy = vz.occupancy(sk.read_scan(scan_path(frame))[:, :3], self.spec)
        return occupancy, target_grid(frame, self.spec)

    def __getitem__(self, v: int) -> tuple[torch.Tensor, torch.Tensor]:
        """bool and uint8 [X, Y, Z] (or [cx, cy, Z] when cropping)."""
        occupancy, target = self.load(v % len(self.frames))
        rng = np.random.default_rng((self.seed, v))
        if self.augment and rng.random() < 0.5:
            occupancy, target = occupancy[:, ::-1], target[:, ::-1]
        if self.crop is not None:
            (cx, cy), (x, y, _) = self.crop, occupancy.shape
            x0, y0 = int(rng.integers(0, x - cx + 1)), int(rng.integers(0, y - cy + 1))
            occupancy, target = occupancy[x0:x0 + cx, y0:y0 + cy], target[x0:x0 + cx, y0:y0 + cy]
        return torch.from_numpy(np.ascontiguousarray(occupancy)), torch.from_numpy(np.ascontiguousarray(target))
