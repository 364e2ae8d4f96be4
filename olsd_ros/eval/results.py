"""Per-frame predictions on disk and the results bag built from them.

Each completed frame's grid is saved as `OUT/predictions/NNNNNN.npz` (uint8 learning ids, compressed)
before the report counts it; `OUT/results/` is then (re)written from the saved grids, so the bag always
holds exactly the report's completed frames, also after --resume. It carries the completion node's
output topics with the input's stamps and frame ids: `/completion_node/completed_map` (PointCloud2
x, y, z, label, rgb) and `/completion_node/semantic_markers` (MarkerArray), messages serialized by rclpy
(the node's own builders) and stored with rosbags as mcap.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from olsd_ros.data.atomic import atomic_path
from olsd_ros.spec import SceneSpec

MAP_TOPIC = "/completion_node/completed_map"
MARKERS_TOPIC = "/completion_node/semantic_markers"
TOPICS = ((MAP_TOPIC, "sensor_msgs/msg/PointCloud2"), (MARKERS_TOPIC, "visualization_msgs/msg/MarkerArray"))


def prediction_path(out: Path, frame: int) -> Path:
    return out / "predictions" / f"{frame:06d}.npz"


def save_prediction(out: Path, frame: int, grid: np.ndarray) -> None:
    with atomic_path(prediction_path(out, frame)) as tmp, open(tmp, "wb") as f:
        np.savez_compressed(f, grid=grid)


def load_prediction(out: Path, frame: int) -> np.ndarray:
    with np.load(prediction_path(out, frame)) as data:
        return data["grid"]


def _latched_qos() -> Any:
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    default = QosTime(0, 0)
    return Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL, default, default,
               QosLiveliness.AUTOMATIC, default, False)


def frame_messages(grid: np.ndarray, spec: SceneSpec, stamp_ns: int, frame_id: str) -> dict[str, bytes]:
    """CDR bytes of the node's two output messages for one grid, by topic."""
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Header

    from olsd_ros.node import messages

    header = Header(frame_id=frame_id)
    header.stamp.sec, header.stamp.nanosec = stamp_ns // 10**9, stamp_ns % 10**9
    cloud = messages.to_ros_cloud(messages.grid_cloud(grid, spec), header)
    return {MAP_TOPIC: serialize_message(cloud),
            MARKERS_TOPIC: serialize_message(messages.semantic_markers(grid, spec, header))}


def write_results_bag(out: Path, frames: list[dict[str, Any]], spec: SceneSpec) -> Path:
    """Write `out/results` (mcap) from the saved predictions of the completed `frames` records, atomically."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    typestore = get_typestore(Stores.ROS2_JAZZY)
    final = out / "results"
    tmp = Path(tempfile.mkdtemp(prefix=".results.", suffix=".part", dir=out))
    try:
        writer = Writer(tmp / "results", version=Writer.VERSION_LATEST, storage_plugin=StoragePlugin.MCAP)
        with writer:
            conns = {topic: writer.add_connection(topic, msgtype, typestore=typestore,
                                                  offered_qos_profiles=[_latched_qos()])
                     for topic, msgtype in TOPICS}
            for rec in sorted(frames, key=lambda r: r["stamp_ns"]):
                grid = load_prediction(out, rec["frame"])
                for topic, data in frame_messages(grid, spec, rec["stamp_ns"], rec["frame_id"]).items():
                    writer.write(conns[topic], rec["stamp_ns"], data)
        if final.exists():
            os.replace(final, tmp / "old")
        os.replace(tmp / "results", final)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return final
