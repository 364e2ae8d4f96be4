"""Per-frame predictions on disk and the results bag built from them.

Each completed frame's grid is saved as `OUT/predictions/NNNNNN.npz` (uint8 learning ids, compressed)
before the report counts it; `OUT/results/` is then (re)written from the saved grids, so the bag always
holds exactly the report's completed frames, also after --resume. It carries the completion node's
output topics with the input's stamps and frame ids: `/completion_node/completed_map` (PointCloud2
x, y, z, label, rgb) and `/completion_node/semantic_markers` (MarkerArray), the node's messages built and
serialized with rosbags (data/rosbag_messages.py; no rclpy) and stored as mcap.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from olsd_ros.data import rosbag_messages as rm
from olsd_ros.data.atomic import atomic_dir, atomic_path
from olsd_ros.data.grid_cloud import class_voxels, grid_cloud
from olsd_ros.spec import SceneSpec

MAP_TOPIC = "/completion_node/completed_map"
MARKERS_TOPIC = "/completion_node/semantic_markers"
TOPICS = ((MAP_TOPIC, rm.CLOUD_TYPE), (MARKERS_TOPIC, rm.MARKERS_TYPE))


def prediction_path(out: Path, frame: int) -> Path:
    return out / "predictions" / f"{frame:06d}.npz"


def save_prediction(out: Path, frame: int, grid: np.ndarray) -> None:
    with atomic_path(prediction_path(out, frame)) as tmp, open(tmp, "wb") as f:
        np.savez_compressed(f, grid=grid)


def load_prediction(out: Path, frame: int) -> np.ndarray:
    with np.load(prediction_path(out, frame)) as data:
        return data["grid"]


def frame_messages(grid: np.ndarray, spec: SceneSpec, stamp_ns: int, frame_id: str) -> dict[str, bytes]:
    """CDR bytes of the node's two output messages for one grid, by topic."""
    cloud = rm.cloud_message(grid_cloud(grid, spec), stamp_ns, frame_id)
    markers = rm.markers_message(class_voxels(grid, spec), float(spec.voxel_size), stamp_ns, frame_id)
    return {MAP_TOPIC: rm.serialize(cloud), MARKERS_TOPIC: rm.serialize(markers)}


def write_results_bag(out: Path, frames: list[dict[str, Any]], spec: SceneSpec) -> Path:
    """Write `out/results` (mcap) from the saved predictions of the completed `frames` records, atomically."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    final = out / "results"
    with atomic_dir(final) as tmp:
        writer = Writer(tmp, version=Writer.VERSION_LATEST, storage_plugin=StoragePlugin.MCAP)
        with writer:
            conns = {topic: writer.add_connection(topic, msgtype, typestore=rm.typestore(),
                                                  offered_qos_profiles=[rm.qos(transient_local=True)])
                     for topic, msgtype in TOPICS}
            for rec in sorted(frames, key=lambda r: r["stamp_ns"]):
                grid = load_prediction(out, rec["frame"])
                for topic, data in frame_messages(grid, spec, rec["stamp_ns"], rec["frame_id"]).items():
                    writer.write(conns[topic], rec["stamp_ns"], data)
    return final
