"""How well a carving rule agrees with ground truth: of the scored voxels, the truth's occupied ones a scan's
rays carve (the observation then forces them empty: lost geometry) and the truth's free ones they carve (free
space the scan proves). Per sequence of a SemanticKITTI folder with voxel ground truth, per margin rule. And how
the online projective carving agrees with the exact ray traversal, on any sequence of scans."""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass, fields
from typing import TypeVar

import numpy as np

from olsd_ros.data.sequence import SequenceReader
from olsd_ros.eval.sources import label_truth
from olsd_ros.grid import carving
from olsd_ros.grid.clean import usable
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE

_Counts = TypeVar("_Counts")


def _summed(total: _Counts, other: _Counts) -> _Counts:
    """`total` with every dataclass field of `other` added to its own (the += of the count classes here)."""
    for field in fields(total):
        setattr(total, field.name, getattr(total, field.name) + getattr(other, field.name))
    return total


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
        return _summed(self, other)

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


@dataclass
class TraversalAgreement:
    """Voxels of some scans: the online projective carving (`fine_tri_state`) against the exact ray traversal
    (`tri_state`), and the seconds each took."""

    voxels: int = 0
    same: int = 0
    hits_differ: int = 0
    online_free: int = 0
    exact_free: int = 0
    both_free: int = 0
    online_s: float = 0.0
    exact_s: float = 0.0

    def add(self, online: np.ndarray, exact: np.ndarray) -> None:
        """online, exact uint8 [X, Y, Z] tri-states of one scan."""
        online_free, exact_free = online == carving.FREE, exact == carving.FREE
        self.voxels += online.size
        self.same += int((online == exact).sum())
        self.hits_differ += int(((online == carving.OCCUPIED) != (exact == carving.OCCUPIED)).sum())
        self.online_free += int(online_free.sum())
        self.exact_free += int(exact_free.sum())
        self.both_free += int((online_free & exact_free).sum())

    def __iadd__(self, other: TraversalAgreement) -> TraversalAgreement:
        return _summed(self, other)

    @property
    def agreement(self) -> float:
        """Share of all voxels in the same state."""
        return self.same / max(self.voxels, 1)

    @property
    def free_precision(self) -> float:
        """Share of the online carving's free voxels that the traversal frees too."""
        return self.both_free / max(self.online_free, 1)

    @property
    def free_recall(self) -> float:
        """Share of the traversal's free voxels that the online carving frees too."""
        return self.both_free / max(self.exact_free, 1)


def traversal_agreement(sequence: str, spec: SceneSpec, margins: tuple[str, ...], reach: int = 1,
                        max_range: float = 80.0, max_frames: int | None = None,
                        ) -> Iterator[tuple[int, dict[str, TraversalAgreement]]]:
    """Yields (frame id, margin -> agreement of that scan) for each scan of the sequence (no truth needed); the
    traversal's time is counted once per scan, in every margin's entry."""
    reader = SequenceReader(sequence, spec.grid)
    for frame_id in reader.frame_ids[:max_frames]:
        xyz = reader.frame(frame_id).scan[:, :3]
        start = time.perf_counter()
        exact = carving.tri_state(xyz, spec, max_range)
        exact_s = time.perf_counter() - start
        out = {}
        for margin in margins:
            start = time.perf_counter()
            online = carving.fine_tri_state(xyz, spec, max_range, reach, margin)
            agreement = TraversalAgreement(online_s=time.perf_counter() - start, exact_s=exact_s)
            agreement.add(online, exact)
            out[margin] = agreement
        yield frame_id, out
