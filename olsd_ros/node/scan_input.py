"""Incoming PointCloud2 -> the points and labels the pipeline takes, or a `Rejected` with a reason.

Pure numpy over the ROS-free codec (works on rclpy messages and `PointCloud` alike). Labels in the
cloud's `label` field are raw ids of the scene's taxonomy (as in the bags `olsd bag` writes), mapped
here to learning ids; instance bits above 16 are ignored.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.errors import DataFormatError
from olsd_ros.spec import SceneSpec

MALFORMED, NO_FRAME, EMPTY, NON_FINITE, OUT_OF_RANGE, OUTSIDE_VOLUME, BAD_LABELS = (
    "malformed", "no_frame", "empty", "non_finite", "out_of_range", "outside_volume", "bad_labels")
"""Rejection reasons (the keys counted in /diagnostics)."""


class Rejected(Exception):
    """A cloud the node cannot complete: `reason` is one of the keys above, the message says why."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class ScanInput:
    """Finite points float32 [N, 3] (sensor frame), learning ids uint8 [N] or None, the output frame."""

    points: np.ndarray
    labels: np.ndarray | None
    frame_id: str
    num_received: int


def _without_field(msg: Any, name: str) -> pc2.PointCloud:
    """`msg` with field `name` hidden (so an unused odd `label` field cannot make the cloud malformed)."""
    fields = [pc2.PointField(f.name, f.offset, f.datatype, f.count) for f in msg.fields if f.name != name]
    return pc2.PointCloud(int(msg.height), int(msg.width), fields, bool(msg.is_bigendian), int(msg.point_step),
                          int(msg.row_step), msg.data, bool(msg.is_dense))


def _decode(msg: Any, use_labels: bool) -> pc2.Points:
    label_types = [f.datatype for f in msg.fields if f.name == "label"]
    if use_labels and label_types and label_types[0] not in pc2.INTEGER_TYPES:
        raise Rejected(BAD_LABELS, f"field 'label' has datatype {label_types[0]}; labels must be an integer type "
                                   "(or set use_labels:=false)")
    try:
        return pc2.read_points(msg if use_labels else _without_field(msg, "label"))
    except DataFormatError as exc:
        raise Rejected(MALFORMED, str(exc)) from None


def _filter(points: pc2.Points, spec: SceneSpec, max_range: float) -> pc2.Points:
    if len(points) == 0:
        raise Rejected(EMPTY, "the cloud has no points")
    finite = pc2.drop_non_finite(points)
    if len(finite) == 0:
        raise Rejected(NON_FINITE, f"all {len(points)} points have a non-finite coordinate")
    if max_range > 0:
        keep = np.linalg.norm(finite.xyz, axis=1) <= max_range
        if not keep.any():
            raise Rejected(OUT_OF_RANGE, f"all {len(finite)} finite points are beyond max_range {max_range} m")
        finite = replace(finite, xyz=finite.xyz[keep], intensity=None,
                         label=None if finite.label is None else finite.label[keep])
    inside = ((finite.xyz >= spec.lower) & (finite.xyz < spec.upper)).all(axis=1)
    if not inside.any():
        raise Rejected(OUTSIDE_VOLUME, f"none of {len(finite)} points lies in the {spec.name} volume "
                                       f"{spec.lower.tolist()}..{spec.upper.tolist()} m (sensor frame)")
    return finite


def prepare(msg: Any, spec: SceneSpec, use_labels: bool, max_range: float, frame_override: str = "") -> ScanInput:
    """Decode, filter and check `msg` (a PointCloud2 with a header); `Rejected` if it cannot be completed."""
    frame_id = frame_override or msg.header.frame_id
    if not frame_id:
        raise Rejected(NO_FRAME, "header.frame_id is empty and the frame_id parameter is not set")
    points = _filter(_decode(msg, use_labels), spec, max_range)
    labels = None
    if use_labels and points.label is not None:
        try:
            labels = spec.taxonomy.to_learning(points.label, source="field 'label'")
        except DataFormatError as exc:
            raise Rejected(BAD_LABELS, str(exc)) from None
    return ScanInput(np.ascontiguousarray(points.xyz, dtype=np.float32), labels, frame_id, int(msg.width * msg.height))
