"""(scan features, split grid) pairs for the scan-conditioned structure model.

Each ground-truth frame gives its scan's coarse evidence (structure.condition.scan_features of
`velodyne/NNNNNN.bin`) and the split grid of `voxels/NNNNNN.label`. Features are computed once per frame and
kept in memory (about 0.6 MB a frame). Items are indexed by virtual index (olsd_ros.train.sampler); v seeds a
random mirror in y of both (the volume is symmetric in y about the sensor, so the mirrored features are those
of the mirrored scan).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch.utils.data import Dataset

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.ssc_dataset import list_voxel_frames, read_scene, scan_path
from olsd_ros.errors import DataFormatError
from olsd_ros.spec import SceneSpec
from olsd_ros.structure.condition import scan_features
from olsd_ros.taxonomy import IGNORE


def split_signal(labels: torch.Tensor, spec: SceneSpec) -> torch.Tensor:
    """uint8 learning ids [..., X, Y, Z] -> bool [..., cx, cy, cz]: coarse cells holding any labelled voxel."""
    occ = (labels != 0) & (labels != IGNORE)
    (cx, cy, cz), (fx, fy, fz) = spec.coarse, spec.coarse_factor
    return occ.reshape(*occ.shape[:-3], cx, fx, cy, fy, cz, fz).any(dim=(-5, -3, -1))


class ScanStructureDataset(Dataset):
    """Items (features float32 [K, cx, cy, cz], split bool [cx, cy, cz]) of the ground-truth frames."""

    def __init__(self, root: str | Path, sequences: list[str], spec: SceneSpec, augment: bool = True,
                 seed: int = 0, max_range: float = 80.0, margin: str = "voxel") -> None:
        self.frames = list_voxel_frames(root, sequences)
        missing = [str(scan_path(f)) for f in self.frames if not scan_path(f).is_file()]
        if missing:
            raise DataFormatError(f"{len(missing)} ground-truth frame(s) without a scan, e.g. {missing[0]}; the "
                                  "conditional structure model trains on scans (velodyne/*.bin) with voxels/*.label")
        self.spec, self.augment, self.seed, self.max_range = spec, augment, seed, max_range
        self.margin = margin  # the carving rule of the features (grid.carving.MARGINS)
        self._cache: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def __len__(self) -> int:
        return len(self.frames)

    def load(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        if i not in self._cache:
            frame = self.frames[i]
            points = sk.read_scan(scan_path(frame))[:, :3]
            points = points[np.linalg.norm(points, axis=1) <= self.max_range]
            labels = read_scene(frame.label_path, self.spec)
            self._cache[i] = (scan_features(points, self.spec, self.max_range, margin=self.margin),
                              split_signal(torch.from_numpy(labels), self.spec).numpy())
        return self._cache[i]

    def __getitem__(self, v: int) -> tuple[torch.Tensor, torch.Tensor]:
        features, split = self.load(v % len(self.frames))
        if self.augment and np.random.default_rng((self.seed, v)).random() < 0.5:
            features, split = features[:, :, ::-1], split[:, ::-1]
        return torch.from_numpy(np.ascontiguousarray(features)), torch.from_numpy(np.ascontiguousarray(split))
