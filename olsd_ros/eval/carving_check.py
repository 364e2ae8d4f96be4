"""How well a carving rule agrees with ground truth: of the scored voxels, the truth's occupied ones a scan's
rays carve (the observation then forces them empty: lost geometry) and the truth's free ones they carve (free
space the scan proves). Per sequence of a SemanticKITTI folder with voxel ground truth, per margin rule."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from olsd_ros.data.sequence import SequenceReader
from olsd_ros.eval.sources import label_truth
from olsd_ros.grid import carving
from olsd_ros.grid.clean import usable
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE


@dataclass
class CarvingCounts:
    """Scored voxels of some frames: truth occupied / free, and how many of each the rule carved."""

    occupied: int = 0
    occupied_carved: int = 0
    free: int = 0
    free_carved: int = 0

    def add(self, carved: np.ndarray, target: np.ndarray, hits: np.ndarray) -> None:
        """carved, hits bool [X, Y, Z]; target uint8 [X, Y, Z] eval ids (0 empty, IGNORE not scored).
        Hit voxels are occupied whatever the carving says and are not counted as carved."""
        scored, carved = target != IGNORE, carved & ~hits
        occupied, free = scored & (target > 0), scored & (target == 0)
        self.occupied += int(occupied.sum())
        self.occupied_carved += int((occupied & carved).sum())
        self.free += int(free.sum())
        self.free_carved += int((free & carved).sum())

    def __iadd__(self, other: CarvingCounts) -> CarvingCounts:
        self.occupied += other.occupied
        self.occupied_carved += other.occupied_carved
        self.free += other.free
        self.free_carved += other.free_carved
        return self

    @property
    def false_free(self) -> float:
        """Share of the truth's occupied voxels carved."""
        return self.occupied_carved / max(self.occupied, 1)

    @property
    def free_proved(self) -> float:
        """Share of the truth's free voxels carved."""
        return self.free_carved / max(self.free, 1)


def carving_counts(sequence: str, spec: SceneSpec, margins: tuple[str, ...], reach: int = 1,
                   max_range: float = 80.0) -> Iterator[tuple[int, dict[str, CarvingCounts]]]:
    """Yields (frame id, margin -> counts of that frame) for each ground-truth frame of the sequence."""
    reader = SequenceReader(sequence, spec.grid)
    for frame_id in reader.voxel_frame_ids():
        truth = label_truth(reader, frame_id, spec)
        if truth is None:
            continue
        target = truth.target.copy()
        if truth.invalid is not None:
            target[truth.invalid] = IGNORE
        xyz = reader.frame(frame_id).scan[:, :3]
        xyz = xyz[usable(xyz, max_range)]
        out = {}
        for margin in margins:
            state = carving.fine_tri_state(xyz, spec, max_range, reach, margin)
            counts = CarvingCounts()
            counts.add(state == carving.FREE, target, state == carving.OCCUPIED)
            out[margin] = counts
        yield frame_id, out
