"""Where the node gets the sensor's pose in `odom_frame`: TF (a full ROS install has tf2_ros) or a
nav_msgs/Odometry topic (`~/odom`) plus the sensor's static offset in the odometry's child frame.

Both answer `lookup(stamp_ns, cloud_frame) -> (pose [4, 4] or None, why not)`; neither blocks the executor.
"""

from __future__ import annotations

import threading
from typing import Any, Protocol

import numpy as np
from nav_msgs.msg import Odometry
from rclpy.node import Node

from olsd_ros.fusion.pose_buffer import PoseBuffer
from olsd_ros.transforms import matrix_to_quaternion, offset_matrix, quaternion_to_matrix


class PoseSource(Protocol):
    def lookup(self, stamp_ns: int, frame_id: str) -> tuple[np.ndarray | None, str]: ...

    def clear(self) -> None: ...


def odometry_message(stamp_ns: int, pose: np.ndarray, parent: str = "odom", child: str = "velodyne") -> Odometry:
    """nav_msgs/Odometry of `child` in `parent` at `stamp_ns` with pose [4, 4] (what OdomPoses reads)."""
    msg = Odometry()
    msg.header.frame_id, msg.child_frame_id = parent, child
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(stamp_ns), 10**9)
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    p.x, p.y, p.z = (float(v) for v in pose[:3, 3])
    q.x, q.y, q.z, q.w = (float(v) for v in matrix_to_quaternion(pose))
    return msg


def tf_available() -> bool:
    try:
        import tf2_ros  # noqa: F401
    except ImportError:
        return False
    return True


def resolve_source(name: str) -> str:
    """auto -> tf where tf2_ros can be imported, else odom."""
    return ("tf" if tf_available() else "odom") if name == "auto" else name


class OdomPoses:
    """Poses from `~/odom`: each message's pose (of child_frame_id in header.frame_id, which must be
    `odom_frame`) times `offset` (the cloud's frame in the child frame), buffered and interpolated."""

    def __init__(self, node: Node, odom_frame: str, offset: tuple[float, ...], warn: Any) -> None:
        self.odom_frame, self.offset, self.warn = odom_frame, offset_matrix(offset), warn
        self.buffer, self.rejected = PoseBuffer(), 0
        self._lock = threading.Lock()
        self.subscription = node.create_subscription(Odometry, "~/odom", self._on_odom, 50)

    def _on_odom(self, msg: Odometry) -> None:
        frame = msg.header.frame_id.lstrip("/")
        if frame != self.odom_frame:
            self.rejected += 1
            self.warn(f"{self.subscription.topic_name}: odometry in frame {frame!r}, expected odom_frame "
                      f"{self.odom_frame!r}: ignored (set odom_frame:={frame} if that is the fixed frame)")
            return
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        pose = quaternion_to_matrix(np.array([p.x, p.y, p.z]), np.array([q.x, q.y, q.z, q.w])) @ self.offset
        if not np.isfinite(pose).all():
            self.rejected += 1
            self.warn(f"{self.subscription.topic_name}: odometry with a non-finite pose: ignored")
            return
        with self._lock:
            self.buffer.add(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec, pose)

    def lookup(self, stamp_ns: int, frame_id: str) -> tuple[np.ndarray | None, str]:
        with self._lock:
            return self.buffer.pose_at(stamp_ns)

    def clear(self) -> None:
        with self._lock:
            self.buffer.clear()


class TfPoses:
    """Poses from TF: `odom_frame` <- the cloud's frame at the scan's stamp (waits at most `timeout_s`)."""

    def __init__(self, node: Node, odom_frame: str, timeout_s: float = 0.1) -> None:
        import tf2_ros
        from rclpy.duration import Duration

        self.odom_frame, self.timeout = odom_frame, Duration(seconds=timeout_s)
        self.buffer = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.buffer, node)
        self.errors = (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException,
                       tf2_ros.TransformException)

    def lookup(self, stamp_ns: int, frame_id: str) -> tuple[np.ndarray | None, str]:
        from rclpy.time import Time

        try:
            t = self.buffer.lookup_transform(self.odom_frame, frame_id, Time(nanoseconds=stamp_ns), self.timeout)
        except self.errors as exc:
            return None, f"TF {self.odom_frame} <- {frame_id}: {exc}"
        tr, q = t.transform.translation, t.transform.rotation
        return quaternion_to_matrix(np.array([tr.x, tr.y, tr.z]), np.array([q.x, q.y, q.z, q.w])), ""

    def clear(self) -> None:
        self.buffer.clear()
