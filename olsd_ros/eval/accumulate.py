"""Ground truth accumulated from labeled scans, SemanticKITTI style, for sequences without voxel labels.

The labeled scans of frames i-K..i+K are moved with their poses into the sensor frame of frame i and
voxelized with the per-voxel majority label (`semantic_grid`: unlabeled points do not vote; a voxel hit
only by unlabeled points is 255 and so not scored). Like the official data, moving objects smear along
their path (a car driving by fills every voxel it passed through) since the scans are static-merged.
`invalid` marks the voxels nobody saw: neither crossed by a ray of frame i's own scan nor hit by any
accumulated point, so unobserved space is not scored as empty.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Iterator
from typing import Protocol, TypeVar

import numpy as np

from olsd_ros.errors import DataFormatError
from olsd_ros.grid.carving import free_space
from olsd_ros.grid.voxelize import semantic_grid
from olsd_ros.spec import SceneSpec


class LabeledScan(Protocol):
    """What accumulation needs of a frame: xyz [N, 3] (sensor frame), learning labels [N], pose [4, 4]
    (sensor -> a common world frame), and an index for messages."""

    index: int
    xyz: np.ndarray
    pose: np.ndarray | None


T = TypeVar("T")


def windows(frames: Iterable[T], k: int) -> Iterator[tuple[T, list[T]]]:
    """(frame i, frames i-K..i+K clipped to the stream) for every frame, reading at most 2K+1 ahead."""
    if k < 0:
        raise DataFormatError(f"accumulate: K must be >= 0, got {k}")
    buf: deque[T] = deque()
    start = centre = 0
    for frame in frames:
        buf.append(frame)
        if start + len(buf) - 1 - centre >= k:
            yield buf[centre - start], list(buf)
            centre += 1
            start = _trim(buf, start, centre, k)
    while centre < start + len(buf):
        yield buf[centre - start], list(buf)
        centre += 1
        start = _trim(buf, start, centre, k)


def _trim(buf: deque, start: int, centre: int, k: int) -> int:
    while buf and centre - start > k:
        buf.popleft()
        start += 1
    return start


def to_frame(xyz: np.ndarray, pose_src: np.ndarray, pose_dst: np.ndarray) -> np.ndarray:
    """Points [N, 3] of a sensor at `pose_src` expressed in the sensor frame at `pose_dst` (float64)."""
    rel = np.linalg.inv(pose_dst) @ pose_src
    return np.asarray(xyz, dtype=np.float64)[:, :3] @ rel[:3, :3].T + rel[:3, 3]


def accumulated_truth(centre: LabeledScan, window: list[LabeledScan], labels: list[np.ndarray], spec: SceneSpec,
                      max_range: float = 80.0) -> tuple[np.ndarray, np.ndarray]:
    """(target uint8 [X, Y, Z] learning ids with 255 = unscored, invalid bool [X, Y, Z]) for `centre`,
    from the scans of `window` (centre included) and their learning labels `labels` (same order)."""
    missing = [f.index for f in window if f.pose is None]
    if missing:
        raise DataFormatError(f"accumulate: frames {missing} have no pose; accumulation needs poses")
    points = np.concatenate([to_frame(f.xyz, f.pose, centre.pose) for f in window])
    target = semantic_grid(points, np.concatenate(labels), spec)
    invalid = ~(free_space(centre.xyz, spec, max_range) | (target > 0))
    return target, invalid
