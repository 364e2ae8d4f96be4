"""ROS 2 Jazzy messages as rosbags objects, without rclpy: the one typestore, QoS profiles and message builders
for what our bags carry (clouds, TF, the node's semantic markers), CDR-serialized by rosbags."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data.grid_cloud import ClassVoxels

CLOUD_TYPE = "sensor_msgs/msg/PointCloud2"
TF_TYPE = "tf2_msgs/msg/TFMessage"
ODOM_TYPE = "nav_msgs/msg/Odometry"
MARKERS_TYPE = "visualization_msgs/msg/MarkerArray"
_NUMPY = {"bool": np.bool_, "byte": np.uint8, "char": np.uint8, "int8": np.int8, "uint8": np.uint8,
          "int16": np.int16, "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32, "int64": np.int64,
          "uint64": np.uint64, "float32": np.float32, "float64": np.float64}
_IDL_DEFAULTS = {"geometry_msgs/msg/Quaternion": {"w": 1.0}}
"""Field defaults of the message definitions (rosbags' field lists do not carry them; rclpy applies them)."""


@lru_cache(maxsize=1)
def typestore() -> Any:
    """The rosbags typestore of ROS 2 Jazzy (built once)."""
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_JAZZY)


def qos(transient_local: bool) -> Any:
    """Reliable keep-last QoS; transient-local depth 1 for latched topics, volatile depth 10 otherwise."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    durability = QosDurability.TRANSIENT_LOCAL if transient_local else QosDurability.VOLATILE
    default = QosTime(0, 0)
    return Qos(QosHistory.KEEP_LAST, 1 if transient_local else 10, QosReliability.RELIABLE, durability,
               default, default, QosLiveliness.AUTOMATIC, default, False)


def _default(kind: Any) -> Any:
    """The zero value of a rosbags field type (0, "", nested message, zeros array, empty sequence)."""
    from rosbags.typesys.base import Nodetype

    node, detail = kind
    if node == Nodetype.BASE:
        name = detail[0]
        return "" if name == "string" else (False if name == "bool" else _NUMPY[name](0).item())
    if node == Nodetype.NAME:
        return message(detail)
    inner, length = detail
    numeric = inner[0] == Nodetype.BASE and inner[1][0] in _NUMPY
    if node == Nodetype.ARRAY:
        return np.zeros(length, _NUMPY[inner[1][0]]) if numeric else [_default(inner) for _ in range(length)]
    return np.zeros(0, _NUMPY[inner[1][0]]) if numeric else []


def message(msgtype: str, **fields: Any) -> Any:
    """A `msgtype` message with the given fields, every other field at its definition's default (else zero)."""
    _, defs = typestore().fielddefs[msgtype]
    fields = {**_IDL_DEFAULTS.get(msgtype, {}), **fields}
    values = {name: fields.pop(name) if name in fields else _default(kind) for name, kind in defs}
    if fields:
        raise TypeError(f"{msgtype} has no field(s) {sorted(fields)}")
    return typestore().types[msgtype](**values)


def serialize(msg: Any) -> bytes:
    """CDR bytes of a rosbags message."""
    return bytes(typestore().serialize_cdr(msg, msg.__msgtype__))


def header(stamp_ns: int, frame_id: str) -> Any:
    stamp = message("builtin_interfaces/msg/Time", sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)
    return message("std_msgs/msg/Header", stamp=stamp, frame_id=frame_id)


def cloud_message(cloud: pc2.PointCloud, stamp_ns: int, frame_id: str) -> Any:
    """sensor_msgs/PointCloud2 carrying `cloud`."""
    fields = [message("sensor_msgs/msg/PointField", name=f.name, offset=f.offset, datatype=f.datatype, count=f.count)
              for f in cloud.fields]
    return message(CLOUD_TYPE, header=header(stamp_ns, frame_id), height=cloud.height, width=cloud.width,
                   fields=fields, is_bigendian=cloud.is_bigendian, point_step=cloud.point_step,
                   row_step=cloud.row_step, data=np.frombuffer(cloud.data, dtype=np.uint8), is_dense=cloud.is_dense)


def tf_message(stamp_ns: int, parent: str, child: str, translation: np.ndarray, quaternion: np.ndarray) -> Any:
    """tf2_msgs/TFMessage with one transform of `child` in `parent`: translation (m), quaternion (x, y, z, w)."""
    (tx, ty, tz), (qx, qy, qz, qw) = (float(v) for v in translation), (float(v) for v in quaternion)
    transform = message("geometry_msgs/msg/Transform",
                        translation=message("geometry_msgs/msg/Vector3", x=tx, y=ty, z=tz),
                        rotation=message("geometry_msgs/msg/Quaternion", x=qx, y=qy, z=qz, w=qw))
    stamped = message("geometry_msgs/msg/TransformStamped", header=header(stamp_ns, parent), child_frame_id=child,
                      transform=transform)
    return message(TF_TYPE, transforms=[stamped])


def odometry_message(stamp_ns: int, parent: str, child: str, translation: np.ndarray,
                     quaternion: np.ndarray) -> Any:
    """nav_msgs/Odometry: the pose of `child` in `parent` (translation m, quaternion x, y, z, w); twist and
    covariances zero (unknown)."""
    (tx, ty, tz), (qx, qy, qz, qw) = (float(v) for v in translation), (float(v) for v in quaternion)
    pose = message("geometry_msgs/msg/Pose", position=message("geometry_msgs/msg/Point", x=tx, y=ty, z=tz),
                   orientation=message("geometry_msgs/msg/Quaternion", x=qx, y=qy, z=qz, w=qw))
    return message(ODOM_TYPE, header=header(stamp_ns, parent), child_frame_id=child,
                   pose=message("geometry_msgs/msg/PoseWithCovariance", pose=pose))


def markers_message(classes: list[ClassVoxels], voxel_size: float, stamp_ns: int, frame_id: str) -> Any:
    """visualization_msgs/MarkerArray as the node publishes it: DELETEALL, then one CUBE_LIST per class."""
    types = typestore().types["visualization_msgs/msg/Marker"]
    head = header(stamp_ns, frame_id)
    markers = [message("visualization_msgs/msg/Marker", header=head, action=types.DELETEALL)]
    size = message("geometry_msgs/msg/Vector3", x=voxel_size, y=voxel_size, z=voxel_size)
    for c in classes:
        r, g, b = c.rgb
        points = [message("geometry_msgs/msg/Point", x=x, y=y, z=z) for x, y, z in c.centers.tolist()]
        markers.append(message(
            "visualization_msgs/msg/Marker", header=head, ns=c.name, id=c.learning_id, type=types.CUBE_LIST,
            action=types.ADD, scale=size,
            color=message("std_msgs/msg/ColorRGBA", r=r, g=g, b=b, a=1.0), points=points))
    return message(MARKERS_TYPE, markers=markers)
