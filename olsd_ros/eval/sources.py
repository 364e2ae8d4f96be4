"""Frames to evaluate and their ground truth: a SemanticKITTI sequence folder or a ROS 2 bag.

A frame's `index` is its scan number in a sequence, or its position (0-based) among the bag's clouds;
a bag is matched to a sequence's `voxels/NNNNNN.label` ground truth by that index. Ground truth comes
from voxel label files (raw ids, mapped with the official 0 -> 255 rule, `.invalid` excluded) or is
accumulated from labeled scans (see accumulate.py).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace
from itertools import islice
from pathlib import Path

import numpy as np

from olsd_ros.data.bags import KITTI_EPOCH_NS, read_clouds, read_trajectory
from olsd_ros.data.sequence import SequenceReader
from olsd_ros.errors import DataFormatError
from olsd_ros.eval.accumulate import accumulated_truth, windows
from olsd_ros.eval.metrics import raw_to_eval
from olsd_ros.grid.clean import usable
from olsd_ros.spec import SceneSpec


@dataclass
class EvalFrame:
    """One input scan: xyz float32 [N, 3] in the sensor frame, raw labels uint32 [N] or None,
    pose [4, 4] sensor -> world (None when unknown)."""

    index: int
    stamp_ns: int
    frame_id: str
    xyz: np.ndarray
    labels: np.ndarray | None
    pose: np.ndarray | None


@dataclass
class Truth:
    """target uint8 [X, Y, Z] eval ids (255 = not scored), invalid bool [X, Y, Z] or None."""

    target: np.ndarray
    invalid: np.ndarray | None


def without_near(frame: EvalFrame, min_range: float) -> EvalFrame:
    """The frame without its points within `min_range` m of the sensor (the robot's own body; 0: all kept)."""
    if min_range <= 0:
        return frame
    keep = usable(frame.xyz, float("inf"), min_range)
    return replace(frame, xyz=frame.xyz[keep], labels=None if frame.labels is None else frame.labels[keep])


@dataclass(frozen=True)
class SourceOptions:
    """ground_truth: a sequence folder with voxels/*.label for a bag input; accumulate: K (None = off);
    odom_frame: the TF parent of the bag's sensor poses; topic: the bag's cloud topic (None = its only one)."""

    ground_truth: str | None = None
    accumulate: int | None = None
    odom_frame: str = "odom"
    topic: str | None = None
    max_range: float = 80.0


def input_kind(path: str | Path) -> str:
    """"bag" (a folder with metadata.yaml) or "sequence" (a folder with velodyne/); DataFormatError otherwise."""
    path = Path(path)
    if (path / "metadata.yaml").is_file():
        return "bag"
    if (path / "velodyne").is_dir():
        return "sequence"
    raise DataFormatError(f"{path}: neither a ROS 2 bag (metadata.yaml) nor a SemanticKITTI sequence (velodyne/)")


def sequence_frames(reader: SequenceReader, frame_ids: list[int]) -> Iterator[EvalFrame]:
    from olsd_ros.data import semantickitti as sk

    for fid in frame_ids:
        scan = sk.read_scan(reader.root / "velodyne" / f"{fid:06d}.bin")
        label_path = reader.root / "labels" / f"{fid:06d}.label"
        labels = sk.read_point_labels(label_path, len(scan)) if label_path.is_file() else None
        stamp = KITTI_EPOCH_NS + round(float(reader.times[fid]) * 1e9)
        yield EvalFrame(fid, stamp, "velodyne", scan[:, :3], labels, reader.poses[fid])


def _bag_frames(bag: Path, topic: str | None, odom_frame: str, with_poses: bool) -> Iterator[EvalFrame]:
    trajectory = None
    for index, cloud in enumerate(read_clouds(bag, topic)):
        pose = None
        if with_poses:
            if trajectory is None:
                trajectory = read_trajectory(bag, odom_frame, cloud.frame_id.lstrip("/"))
            pose = trajectory.pose_at(cloud.stamp_ns)
        yield EvalFrame(index, cloud.stamp_ns, cloud.frame_id, cloud.xyz, cloud.labels, pose)


def label_truth(reader: SequenceReader, frame_id: int, spec: SceneSpec) -> Truth | None:
    """The voxels/NNNNNN.label ground truth of a frame (with its .invalid), or None where there is none."""
    voxels = reader.voxels(frame_id)
    if "label" not in voxels:
        return None
    return Truth(raw_to_eval(voxels["label"], spec.taxonomy), voxels.get("invalid"))


def _labeled_frames(reader: SequenceReader) -> list[int]:
    return [f for f in reader.frame_ids if (reader.root / "voxels" / f"{f:06d}.label").is_file()]


def _accumulated(frames: Iterator[EvalFrame], k: int, spec: SceneSpec,
                 max_range: float) -> Iterator[tuple[EvalFrame, Truth]]:
    for centre, window in windows(frames, k):
        unlabeled = [f.index for f in window if f.labels is None]
        if unlabeled:
            raise DataFormatError(f"accumulate: frames {unlabeled} have no point labels; accumulation needs them")
        labels = [spec.taxonomy.to_learning(f.labels, f"frame {f.index} labels") for f in window]
        target, invalid = accumulated_truth(centre, window, labels, spec, max_range)
        yield centre, Truth(target, invalid)


def frames_with_truth(path: str | Path, spec: SceneSpec, opts: SourceOptions,
                      limit: int | None = None) -> Iterator[tuple[EvalFrame, Truth | None]]:
    """The frames to evaluate, each with its ground truth (None: unscored), at most `limit` of them.

    Sequence: the frames with voxels/*.label (or every scan with --accumulate). Bag: every cloud, matched
    to `opts.ground_truth` (only the frames it has labels for) or accumulated; unscored without either.
    """
    path = Path(path)
    kind = input_kind(path)
    if kind == "sequence":
        reader = SequenceReader(path, spec.grid)
        if opts.accumulate is not None:
            stream = _accumulated(sequence_frames(reader, reader.frame_ids), opts.accumulate, spec, opts.max_range)
        else:
            ids = _labeled_frames(reader)
            if not ids:
                raise DataFormatError(f"{path}: no voxels/*.label ground truth; pass --accumulate K to build it "
                                      "from the labeled scans")
            stream = ((f, label_truth(reader, f.index, spec)) for f in sequence_frames(reader, ids))
        return islice(stream, limit)
    frames = _bag_frames(path, opts.topic, opts.odom_frame, opts.accumulate is not None)
    if opts.accumulate is not None:
        return islice(_accumulated(frames, opts.accumulate, spec, opts.max_range), limit)
    if opts.ground_truth is None:
        return islice(((f, None) for f in frames), limit)
    truth = SequenceReader(opts.ground_truth, spec.grid)
    labeled = set(_labeled_frames(truth))
    if not labeled:
        raise DataFormatError(f"{opts.ground_truth}: no voxels/*.label ground truth to match the bag's frames to")
    return islice(((f, label_truth(truth, f.index, spec)) for f in frames if f.index in labeled), limit)
