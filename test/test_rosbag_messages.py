"""Messages built with rosbags (results bags, no rclpy) carry exactly the node's rclpy messages."""

from __future__ import annotations

import numpy as np
import pytest

from olsd_ros.data import rosbag_messages as rm
from olsd_ros.eval.results import MAP_TOPIC, MARKERS_TOPIC, frame_messages
from olsd_ros.spec import get_spec

SPEC = get_spec("kitti")


def toy_grid() -> np.ndarray:
    grid = np.zeros(SPEC.grid, dtype=np.uint8)
    rng = np.random.default_rng(0)
    idx = rng.integers(0, [256, 256, 32], size=(300, 3))
    grid[tuple(idx.T)] = rng.choice([1, 9, 15, 255], size=300)
    return grid


def test_results_messages_equal_the_nodes_cdr():
    serialization = pytest.importorskip("rclpy.serialization")
    from std_msgs.msg import Header

    from olsd_ros.data.grid_cloud import grid_cloud
    from olsd_ros.node import messages

    grid, stamp_ns = toy_grid(), 1_317_600_000_123_456_789
    header = Header(frame_id="velodyne")
    header.stamp.sec, header.stamp.nanosec = stamp_ns // 10**9, stamp_ns % 10**9
    ours = frame_messages(grid, SPEC, stamp_ns, "velodyne")

    def normalised(data: bytes, msgtype: str) -> bytes:  # rclpy leaves alignment padding uninitialised
        return rm.serialize(rm.typestore().deserialize_cdr(data, msgtype))

    theirs = {MAP_TOPIC: messages.to_ros_cloud(grid_cloud(grid, SPEC), header),
              MARKERS_TOPIC: messages.semantic_markers(grid, SPEC, header)}
    for topic, msgtype in ((MAP_TOPIC, rm.CLOUD_TYPE), (MARKERS_TOPIC, rm.MARKERS_TYPE)):
        assert ours[topic] == normalised(serialization.serialize_message(theirs[topic]), msgtype), topic
    assert len(ours[MARKERS_TOPIC]) > 300 * 24  # every voxel's point is in the markers


def test_message_fills_defaults_and_refuses_unknown_fields():
    m = rm.message("visualization_msgs/msg/Marker", id=3)
    assert m.id == 3 and m.ns == "" and m.pose.orientation.w == 1.0 and len(m.points) == 0  # rclpy's defaults
    assert rm.typestore().deserialize_cdr(rm.serialize(m), m.__msgtype__).id == 3
    with pytest.raises(TypeError, match="no field"):
        rm.message("std_msgs/msg/Header", nonsense=1)
