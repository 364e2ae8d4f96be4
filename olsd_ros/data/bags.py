"""KITTI-style ROS 2 bags (rosbags): written from a SemanticKITTI sequence, read back for evaluation.

A bag holds sensor_msgs/PointCloud2 scans (float32 x, y, z, intensity, 16-byte points; with labels a uint32
`label` field, 20-byte points), `/tf` (odom -> sensor: the velodyne pose in the first velodyne frame) and
`/tf_static` (sensor -> camera, from calib.txt Tr; transient-local QoS, as rosbag2 records it).
Header stamps and bag timestamps are `epoch_ns + times.txt`, in ns.
"""

from __future__ import annotations

import os
import sqlite3
import struct
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data import rosbag_messages as rm
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.atomic import atomic_dir
from olsd_ros.data.rosbag_messages import CLOUD_TYPE, ODOM_TYPE, TF_TYPE
from olsd_ros.data.sequence import SequenceReader
from olsd_ros.errors import DataFormatError, OlsdError, OutputExistsError
from olsd_ros.transforms import interpolate_pose, matrix_to_quaternion, quaternion_to_matrix

KITTI_EPOCH_NS = 1_317_600_000 * 10**9
"""Default stamp of times.txt t = 0: 2011-10-03 00:00:00 UTC (KITTI odometry 00 was recorded that day)."""

STORAGES = ("mcap", "sqlite3")


@contextmanager
def _bag_dir(out_dir: Path, overwrite: bool) -> Iterator[Path]:
    """atomic_dir of a bag folder, refusing to replace anything but a bag (and a bag without `overwrite`)."""
    empty_dir = out_dir.is_dir() and not any(out_dir.iterdir())
    if out_dir.exists() and not empty_dir:
        if not (out_dir / "metadata.yaml").is_file():
            raise OutputExistsError(f"{out_dir}: exists and is not a ROS 2 bag (no metadata.yaml); choose another path")
        if not overwrite:
            raise OutputExistsError(f"{out_dir}: a bag exists already; pass --overwrite (overwrite=True) to replace it")
    with atomic_dir(out_dir) as path:
        yield path


def write_kitti_bag(seq_dir: str | os.PathLike, out_dir: str | os.PathLike, storage: str = "mcap",
                    topic: str = "/velodyne_points", frame: str = "velodyne", odom_frame: str = "odom",
                    with_labels: bool = False, *, camera_frame: str = "camera_gray_left",
                    odom_topic: str = "/odom", epoch_ns: int = KITTI_EPOCH_NS, overwrite: bool = False,
                    progress: bool = True) -> Path:
    """Write the scans of a SemanticKITTI sequence folder as a ROS 2 bag at `out_dir`; returns `out_dir`.

    Per scan: the cloud, /tf `odom_frame` -> `frame` and the same pose as nav_msgs/Odometry on `odom_topic`
    (what the node's pose_source odom reads); /tf_static `frame` -> `camera_frame` once. With `with_labels`,
    every scan needs its labels/NNNNNN.label (raw uint32 ids, in the `label` field).
    """
    from rosbags.rosbag2 import StoragePlugin, Writer
    from tqdm import tqdm

    if storage not in STORAGES:
        raise OlsdError(f"unknown bag storage {storage!r}; expected one of {STORAGES}")
    seq = SequenceReader(seq_dir)
    out_dir = Path(out_dir)
    stamps = [epoch_ns + round(float(seq.times[i]) * 1e9) for i in seq.frame_ids]
    with _bag_dir(out_dir, overwrite) as path:
        writer = Writer(path, version=Writer.VERSION_LATEST, storage_plugin=StoragePlugin[storage.upper()])
        with writer:
            conns = {
                name: writer.add_connection(name, msgtype, typestore=rm.typestore(),
                                            offered_qos_profiles=[rm.qos(latched)])
                for name, msgtype, latched in ((topic, CLOUD_TYPE, False), ("/tf", TF_TYPE, False),
                                               ("/tf_static", TF_TYPE, True), (odom_topic, ODOM_TYPE, False))
            }

            def write(name: str, stamp: int, msg: Any) -> None:
                writer.write(conns[name], stamp, rm.serialize(msg))

            def tf(stamp: int, parent: str, child: str, pose: np.ndarray) -> Any:
                return rm.tf_message(stamp, parent, child, pose[:3, 3], matrix_to_quaternion(pose))

            write("/tf_static", stamps[0], tf(stamps[0], frame, camera_frame, np.linalg.inv(seq.tr_velo_to_cam)))
            frames = tqdm(zip(seq.frame_ids, stamps, strict=True), total=len(seq), desc=f"bag {out_dir.name}",
                          unit="scan", disable=not progress)
            for frame_id, stamp in frames:
                cloud = pc2.pack_columns(pc2.kitti_columns(*_scan_and_labels(seq.root, frame_id, with_labels)))
                write(topic, stamp, rm.cloud_message(cloud, stamp, frame))
                pose = seq.poses[frame_id]
                write("/tf", stamp, tf(stamp, odom_frame, frame, pose))
                write(odom_topic, stamp, rm.odometry_message(stamp, odom_frame, frame, pose[:3, 3],
                                                             matrix_to_quaternion(pose)))
    return out_dir


def _scan_and_labels(root: Path, frame_id: int, with_labels: bool) -> tuple[np.ndarray, np.ndarray | None]:
    scan = sk.read_scan(root / "velodyne" / f"{frame_id:06d}.bin")
    if not with_labels:
        return scan, None
    path = root / "labels" / f"{frame_id:06d}.label"
    if not path.is_file():
        raise DataFormatError(f"{path}: no labels for scan {frame_id}; write the bag without labels instead")
    return scan, sk.read_point_labels(path, len(scan))


_READ_ERRORS: tuple[type[BaseException], ...] = (
    sqlite3.DatabaseError, struct.error, EOFError, KeyError, IndexError, UnicodeDecodeError, ValueError,
    OverflowError, AssertionError,
)
"""What rosbags' storage plugins and CDR deserializer raise on damaged files, besides their own errors."""


def _rosbags_errors() -> tuple[type[BaseException], ...]:
    import apsw  # rosbags' sqlite3 storage
    from rosbags.highlevel import AnyReaderError
    from rosbags.rosbag2 import ReaderError
    from rosbags.serde import SerdeError

    return (AnyReaderError, ReaderError, SerdeError, apsw.Error, *_READ_ERRORS)


def _corrupt(path: Path, exc: BaseException) -> DataFormatError:
    return DataFormatError(
        f"{path}: unreadable, truncated or corrupt bag ({type(exc).__name__}: {exc}); re-record or re-convert it"
        " (the `mcap recover` tool can salvage the complete chunks of a truncated .mcap)"
    )


@contextmanager
def _open_bag(path: str | os.PathLike) -> Iterator[Any]:
    """An open rosbags AnyReader; rosbags and storage errors become DataFormatError naming the bag."""
    from rosbags.highlevel import AnyReader

    path = Path(path)
    if not (path / "metadata.yaml").is_file():
        raise DataFormatError(f"{path}: not a ROS 2 bag (no metadata.yaml); if its .mcap or .db3 file is there, "
                              "`ros2 bag reindex` rebuilds the metadata")
    try:
        with AnyReader([path], default_typestore=rm.typestore()) as reader:
            yield reader
    except DataFormatError:
        raise
    except _rosbags_errors() as exc:
        raise _corrupt(path, exc) from None


MCAP_MAGIC = b"\x89MCAP0\r\n"


def _truncated_mcap(path: Path) -> Path | None:
    """The .mcap file of a bag that lacks its closing magic (the recorder stopped mid-write), else None."""
    files = sorted(path.glob("*.mcap")) if (path / "metadata.yaml").is_file() else []
    if len(files) != 1:
        return None
    with open(files[0], "rb") as f:
        head = f.read(8)
        f.seek(max(f.seek(0, os.SEEK_END) - 8, 0))
        tail = f.read(8)
    return files[0] if head == MCAP_MAGIC and tail != MCAP_MAGIC else None


def _salvaged_messages(path: Path, mcap_file: Path, topic: str | None) -> Iterator[tuple[str, Any]]:
    """(topic, message) of the PointCloud2s in the complete records of a truncated .mcap, in file order: the
    `mcap` package's stream reader (no index needed) up to the cut.

    topic None: the first PointCloud2 topic met. Raises DataFormatError at a corrupt record.
    """
    from mcap.exceptions import EndOfFile, McapError
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader
    from zstandard import ZstdError

    typestore, schemas, channels = rm.typestore(), {}, {}
    try:
        with open(mcap_file, "rb") as f:
            for record in StreamReader(f).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel):
                    channels[record.id] = (record.topic, schemas.get(record.schema_id))
                elif isinstance(record, Message):
                    name, msgtype = channels.get(record.channel_id, (None, None))
                    topic = name if topic is None and msgtype == CLOUD_TYPE else topic
                    if name == topic and msgtype == CLOUD_TYPE:
                        yield name, typestore.deserialize_cdr(record.data, msgtype)
    except EndOfFile:
        return  # the cut: every complete record before it was read
    except (McapError, ZstdError, RuntimeError, *_rosbags_errors()) as exc:  # lz4: RuntimeError
        raise _corrupt(path, exc) from None


def _storage(path: Path) -> str:
    from ruamel.yaml import YAML

    info = YAML(typ="safe").load((path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return str(info["storage_identifier"])


def bag_info(path: str | os.PathLike) -> dict[str, Any]:
    """Storage, start/end stamps (ns), duration (s), message count and {topic: {type, count}} of a bag."""
    with _open_bag(path) as reader:
        count = reader.message_count
        return {
            "path": str(path),
            "storage": _storage(Path(path)),
            "start_ns": reader.start_time if count else None,
            "end_ns": reader.end_time - 1 if count else None,
            "duration_s": (reader.end_time - 1 - reader.start_time) / 1e9 if count else 0.0,
            "message_count": count,
            "topics": {name: {"type": info.msgtype, "count": info.msgcount}
                       for name, info in sorted(reader.topics.items())},
        }


class CloudFrame(NamedTuple):
    """One scan: header stamp (ns), frame id, xyz float32 [N, 3] m, intensity float32 [N] (0 when the cloud
    has none), raw labels uint32 [N] or None. Non-finite points are kept (see pointcloud2.drop_non_finite)."""

    stamp_ns: int
    frame_id: str
    xyz: np.ndarray
    intensity: np.ndarray
    labels: np.ndarray | None


def _stamp_ns(header: Any) -> int:
    return int(header.stamp.sec) * 10**9 + int(header.stamp.nanosec)


def _cloud_topic(reader: Any, path: Path, topic: str | None) -> str:
    clouds = sorted(name for name, info in reader.topics.items() if info.msgtype == CLOUD_TYPE)
    if topic is None and len(clouds) == 1:
        return clouds[0]
    if topic is None:
        raise DataFormatError(f"{path}: {len(clouds)} PointCloud2 topics {clouds}; name the one to read")
    if topic not in clouds:
        raise DataFormatError(f"{path}: no PointCloud2 topic {topic!r}; its PointCloud2 topics are {clouds}")
    return topic


def _indexed_messages(path: Path, topic: str | None) -> Iterator[tuple[str, Any]]:
    """(topic, message) of the PointCloud2s of `topic` of an intact bag, in bag order."""
    with _open_bag(path) as reader:
        topic = _cloud_topic(reader, path, topic)
        conns = [c for c in reader.connections if c.topic == topic]
        for conn, _, raw in reader.messages(connections=conns):
            yield topic, reader.deserialize(raw, conn.msgtype)


def _frame(path: Path, topic: str, index: int, msg: Any) -> CloudFrame:
    try:
        points = pc2.read_points(msg)
    except DataFormatError as exc:
        raise DataFormatError(f"{path}: {topic} message {index}: {exc}") from None
    intensity = np.zeros(len(points), np.float32) if points.intensity is None else points.intensity
    return CloudFrame(_stamp_ns(msg.header), msg.header.frame_id, points.xyz, intensity, points.label)


def read_clouds(path: str | os.PathLike, topic: str | None = None) -> Iterator[CloudFrame]:
    """The PointCloud2 scans of `topic` (default: the bag's only PointCloud2 topic), in bag order.

    Damage keeps what can be read: every scan yielded is decoded from an intact message, and at the first
    damage a DataFormatError names the bag and the number of scans read before it. A truncated .mcap (no
    footer: the recorder stopped mid-write) is scanned record by record, so the scans of its complete chunks
    are yielded before that error; a damaged .db3 or index fails when opened or at the damaged message.
    """
    path = Path(path)
    mcap = _truncated_mcap(path)
    messages = _indexed_messages(path, topic) if mcap is None else _salvaged_messages(path, mcap, topic)
    read = 0
    try:
        for index, (name, msg) in enumerate(messages):
            yield _frame(path, name, index, msg)
            read += 1
    except DataFormatError as exc:
        raise DataFormatError(f"{exc} [{read} scans read before the error]") from None
    if mcap is not None:
        raise DataFormatError(f"{path}: unreadable, truncated or corrupt bag ({mcap.name} has no footer): read the "
                              f"{read} scans of its complete chunks, the rest is lost; re-record it or run "
                              "`mcap recover` on it")


@dataclass
class Trajectory:
    """Poses of `child` in `parent` from TF: stamps int64 [M] ns (increasing), translations [M, 3] m,
    quaternions [M, 4] (x, y, z, w)."""

    parent: str
    child: str
    stamps_ns: np.ndarray
    translations: np.ndarray
    quaternions: np.ndarray

    def pose_at(self, stamp_ns: int) -> np.ndarray:
        """[4, 4] pose at `stamp_ns`, interpolated (linear translation, slerp rotation) between TF stamps."""
        stamps = self.stamps_ns
        if not len(stamps) or stamp_ns < stamps[0] or stamp_ns > stamps[-1]:
            span = f"{stamps[0]}..{stamps[-1]} ns" if len(stamps) else "no stamps"
            raise DataFormatError(f"TF {self.parent} -> {self.child}: no pose at {stamp_ns} ns (TF covers {span})")
        i = int(np.clip(np.searchsorted(stamps, stamp_ns, side="right") - 1, 0, max(len(stamps) - 2, 0)))
        pose = quaternion_to_matrix(self.translations[i], self.quaternions[i])
        if len(stamps) == 1 or stamps[i] == stamp_ns:
            return pose
        after = quaternion_to_matrix(self.translations[i + 1], self.quaternions[i + 1])
        return interpolate_pose(pose, after, (stamp_ns - stamps[i]) / (stamps[i + 1] - stamps[i]))


def read_trajectory(path: str | os.PathLike, parent: str = "odom", child: str = "velodyne") -> Trajectory:
    """The direct `parent` -> `child` transforms of a bag's /tf and /tf_static (no chaining through frames)."""
    path = Path(path)
    rows: dict[int, np.ndarray] = {}
    with _open_bag(path) as reader:
        conns = [c for c in reader.connections if c.topic in ("/tf", "/tf_static") and c.msgtype == TF_TYPE]
        for conn, _, raw in reader.messages(connections=conns):
            for t in reader.deserialize(raw, conn.msgtype).transforms:
                if t.header.frame_id.lstrip("/") == parent and t.child_frame_id.lstrip("/") == child:
                    tr, rot = t.transform.translation, t.transform.rotation
                    rows[_stamp_ns(t.header)] = np.array([tr.x, tr.y, tr.z, rot.x, rot.y, rot.z, rot.w])
    if not rows:
        raise DataFormatError(f"{path}: no TF transform {parent} -> {child} on /tf or /tf_static")
    stamps = np.array(sorted(rows), dtype=np.int64)
    table = np.array([rows[s] for s in stamps])
    return Trajectory(parent, child, stamps, table[:, :3], table[:, 3:])
