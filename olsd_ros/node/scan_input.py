"""Incoming PointCloud2 -> the points and labels the pipeline takes, or a `Rejected` with a reason.

Pure numpy over the ROS-free codec (works on rclpy messages and `PointCloud` alike). Labels in the
cloud's `label` field are raw ids of the scene's taxonomy (as in the bags `olsd bag` writes), mapped
here to learning ids; instance bits above 16 are ignored.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.errors import DataFormatError
from olsd_ros.grid.clean import ScanError, clean_points
from olsd_ros.spec import SceneSpec

MALFORMED, NO_FRAME, BAD_FRAME, OUTSIDE_VOLUME, BAD_LABELS = (
    "malformed", "no_frame", "bad_frame", "outside_volume", "bad_labels")
"""Rejection reasons (the keys counted in /diagnostics), with grid.clean's EMPTY, NON_FINITE and OUT_OF_RANGE."""
SHOWN_FRAME_CHARS = 64
"""A hostile frame id is shown cut to this length in reasons and logs."""


class Rejected(Exception):
    """A cloud the node cannot complete: `reason` is one of the keys above, the message says why."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class ScanInput:
    """Finite points float32 [N, 3] (sensor frame), learning ids uint8 [N] or None, the output frame, and a
    warning about an accepted cloud ("" if none)."""

    points: np.ndarray
    labels: np.ndarray | None
    frame_id: str
    num_received: int
    warning: str = ""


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


def _filter(points: pc2.Points, spec: SceneSpec, max_range: float, min_range: float) -> pc2.Points:
    try:
        clean = clean_points(points.xyz, max_range, source="the cloud", min_range=min_range)
    except ScanError as exc:
        raise Rejected(exc.reason, str(exc)) from None
    kept = pc2.Points(clean.xyz.astype(np.float32), None, None if points.label is None else points.label[clean.keep])
    inside = ((kept.xyz >= spec.lower) & (kept.xyz < spec.upper)).all(axis=1)
    if not inside.any():
        raise Rejected(OUTSIDE_VOLUME, f"none of {len(kept)} points lies in the {spec.name} volume "
                                       f"{spec.lower.tolist()}..{spec.upper.tolist()} m (sensor frame)")
    return kept


def _shown(frame: str) -> str:
    return repr(frame if len(frame) <= SHOWN_FRAME_CHARS else frame[:SHOWN_FRAME_CHARS] + "...")


def _frame_problem(frame: str) -> str:
    """Why `frame` cannot name a tf2 frame ("" if it can)."""
    if frame.startswith("/"):
        return "starts with '/' (tf2 frame ids cannot)"
    if not frame.isprintable() or any(c.isspace() for c in frame):
        return "contains whitespace or control characters"
    return ""


def output_frame(cloud_frame: str, frame_override: str) -> tuple[str, str]:
    """The frame of the outputs and a warning ("" if none): the frame_id parameter when set (warning if the
    cloud names another frame), else the cloud's own frame, which must be a usable tf2 frame id."""
    if frame_override:
        differs = cloud_frame and cloud_frame != frame_override
        return frame_override, (f"header.frame_id {_shown(cloud_frame)} differs from the frame_id parameter "
                                f"{frame_override!r}; the outputs are labelled {frame_override!r}" if differs else "")
    if not cloud_frame:
        raise Rejected(NO_FRAME, "header.frame_id is empty and the frame_id parameter is not set")
    problem = _frame_problem(cloud_frame)
    if problem:
        raise Rejected(BAD_FRAME, f"header.frame_id {_shown(cloud_frame)} {problem}; fix the driver's frame "
                                  "or set the frame_id parameter")
    return cloud_frame, ""


def prepare(msg: Any, spec: SceneSpec, use_labels: bool, max_range: float, frame_override: str = "",
            min_range: float = 0.0) -> ScanInput:
    """Decode, filter and check `msg` (a PointCloud2 with a header); `Rejected` if it cannot be completed.
    Points within `min_range` m of the sensor (the robot's own body) and beyond `max_range` (> 0) are dropped."""
    frame_id, warning = output_frame(msg.header.frame_id, frame_override)
    points = _filter(_decode(msg, use_labels), spec, max_range, min_range)
    labels = None
    if use_labels and points.label is not None:
        try:
            labels = spec.taxonomy.to_learning(points.label, source="field 'label'")
        except DataFormatError as exc:
            raise Rejected(BAD_LABELS, str(exc)) from None
    return ScanInput(np.ascontiguousarray(points.xyz, dtype=np.float32), labels, frame_id,
                     int(msg.width * msg.height), warning)
