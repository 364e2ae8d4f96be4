"""The node's pose sources without DDS: TF through a stand-in tf2_ros module (the PyPI ROS wheels have none),
odometry messages through the callback, the source resolution."""

from __future__ import annotations

import sys
import types

import numpy as np
import pytest

from olsd_ros.node import poses
from olsd_ros.transforms import offset_matrix

pytestmark = pytest.mark.slow  # imports rclpy / nav_msgs


class TfError(Exception):
    pass


def fake_tf2(transform=None):
    """A tf2_ros stand-in whose Buffer answers every lookup with `transform` (or raises LookupException)."""
    mod = types.ModuleType("tf2_ros")
    mod.LookupException = mod.ConnectivityException = mod.ExtrapolationException = TfError
    mod.TransformException = TfError

    class Buffer:
        def lookup_transform(self, target, source, time, timeout):
            if transform is None:
                raise TfError(f'"{source}" passed to lookupTransform argument source_frame does not exist')
            self.asked = (target, source, time.nanoseconds)
            return transform

        def clear(self):
            pass

    mod.Buffer = Buffer
    mod.TransformListener = lambda buffer, node: None
    return mod


def stamped(translation, quaternion):
    from geometry_msgs.msg import TransformStamped

    t = TransformStamped()
    (t.transform.translation.x, t.transform.translation.y, t.transform.translation.z) = translation
    (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w) = quaternion
    return t


def test_tf_source_turns_transforms_into_poses_and_failures_into_reasons(monkeypatch):
    s = np.sin(np.pi / 4)
    monkeypatch.setitem(sys.modules, "tf2_ros", fake_tf2(stamped((1.0, 2.0, 3.0), (0.0, 0.0, s, s))))
    assert poses.tf_available() and poses.resolve_source("auto") == "tf"
    source = poses.TfPoses(node=None, odom_frame="odom")
    pose, why = source.lookup(1_500_000_000, "velodyne")
    assert why == "" and source.buffer.asked == ("odom", "velodyne", 1_500_000_000)
    np.testing.assert_allclose(pose, offset_matrix((1, 2, 3, 0, 0, np.pi / 2)), atol=1e-12)
    monkeypatch.setitem(sys.modules, "tf2_ros", fake_tf2(None))
    pose, why = poses.TfPoses(node=None, odom_frame="odom").lookup(0, "lidar")
    assert pose is None and why.startswith("TF odom <- lidar:") and "does not exist" in why


def test_source_resolution_without_tf2(monkeypatch):
    monkeypatch.setitem(sys.modules, "tf2_ros", None)  # import fails
    assert not poses.tf_available()
    assert poses.resolve_source("auto") == "odom" and poses.resolve_source("tf") == "tf"


def test_odometry_callback_applies_the_offset_and_refuses_the_wrong_frame():
    from nav_msgs.msg import Odometry

    class Node:
        def create_subscription(self, *args):
            return types.SimpleNamespace(topic_name="/completion_node/odom")

    warnings = []
    source = poses.OdomPoses(Node(), "odom", (0.5, 0.0, 1.7, 0.0, 0.0, 0.0), warnings.append)
    msg = Odometry()
    msg.header.frame_id = "odom"
    msg.header.stamp.sec = 3
    msg.pose.pose.position.x, msg.pose.pose.orientation.w = 10.0, 1.0
    source._on_odom(msg)
    pose, why = source.lookup(3 * 10**9, "velodyne")
    assert why == "" and np.allclose(pose[:3, 3], (10.5, 0.0, 1.7))  # base pose x sensor offset
    msg.header.frame_id = "map"
    source._on_odom(msg)
    assert source.rejected == 1 and "frame 'map', expected odom_frame 'odom'" in warnings[0]
    msg.header.frame_id, msg.pose.pose.position.x = "odom", float("nan")
    source._on_odom(msg)
    assert source.rejected == 2 and "non-finite" in warnings[1] and len(source.buffer) == 1
