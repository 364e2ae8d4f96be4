"""`olsd replay`: a bag of the real SemanticKITTI sample published over real DDS (in-process, own domain,
large-message Fast DDS profile) into a subscriber; counts and stamps match the bag; missing topics named;
Ctrl-C on a looping replay in a subprocess exits cleanly."""

from __future__ import annotations

import importlib.util
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from ros_helpers import PROFILE, ros_test_context

from olsd_ros.data.bags import read_clouds, write_kitti_bag
from olsd_ros.errors import DataFormatError
from olsd_ros.replay import ReplayOptions, replay

pytestmark = pytest.mark.slow  # DDS: `make test-all`

DOMAIN_ID = 205 + os.getpid() % 25  # its own domains: test_node(_process) use 1..201
HAS_TF2 = importlib.util.find_spec("tf2_msgs") is not None


@pytest.fixture(scope="module")
def kitti_bag(kitti_seq, tmp_path_factory) -> Path:
    return write_kitti_bag(kitti_seq, tmp_path_factory.mktemp("bag") / "kitti", progress=False)


@pytest.fixture(scope="module")
def ros_context():
    with ros_test_context(DOMAIN_ID) as context:
        yield context


def test_replay_publishes_every_cloud_with_its_stamp_and_the_clock(kitti_bag, ros_context):
    from nav_msgs.msg import Odometry
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import PointCloud2

    node = Node("olsd_replay_test_sub", context=ros_context)
    clouds, clocks, odometry = [], [], []
    node.create_subscription(Odometry, "/completion_node/odom", odometry.append, 20)
    node.create_subscription(PointCloud2, "/velodyne_points", clouds.append,
                             QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE))
    node.create_subscription(Clock, "/clock", clocks.append, 50)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        opts = ReplayOptions(rate=4.0, clock=True, wait_subscribers=1, wait_timeout_s=15.0, delay_s=0.3,
                             progress=False, odom_to="/completion_node/odom")
        t0 = time.monotonic()
        stats = replay(kitti_bag, opts, context=ros_context)
        elapsed = time.monotonic() - t0
        deadline = time.monotonic() + 10.0
        while (len(clouds) < 3 or len(odometry) < 3) and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        executor.shutdown()
        node.destroy_node()
    expected = [c.stamp_ns for c in read_clouds(kitti_bag)]
    got = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in clouds]
    assert stats.published["/velodyne_points"] == 3 and not stats.interrupted  # the 3 frames of test/data
    assert got == expected
    assert stats.published["/odom"] == 3  # renamed to the node's ~/odom
    assert [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in odometry] == expected
    assert {(m.header.frame_id, m.child_frame_id) for m in odometry} == {("odom", "velodyne")}
    assert clouds[0].width > 100_000  # the full ~2 MB scans came through
    assert elapsed >= 0.9 * (expected[-1] - expected[0]) / 1e9 / 4.0  # paced, not dumped
    clock_ns = [c.clock.sec * 10**9 + c.clock.nanosec for c in clocks]
    assert clock_ns and expected[0] <= min(clock_ns) and max(clock_ns) <= expected[-1]
    if HAS_TF2:
        assert stats.published["/tf"] == 3 and stats.published["/tf_static"] == 1
    else:
        assert set(stats.skipped) == {"/tf", "/tf_static"} and "tf2_msgs" in stats.skipped["/tf"]


def test_missing_topic_names_the_topics_present(kitti_bag, ros_context):
    with pytest.raises(DataFormatError, match=r"no PointCloud2 topic '/points'.*/velodyne_points \(sensor_msgs"):
        replay(kitti_bag, ReplayOptions(topic="/points", progress=False), context=ros_context)
    with pytest.raises(DataFormatError, match="no PointCloud2 topic '/tf'"):
        replay(kitti_bag, ReplayOptions(topic="/tf", progress=False), context=ros_context)


def test_ctrl_c_stops_a_looping_replay_cleanly(kitti_bag, ros_context):
    from rclpy.node import Node

    env = {**os.environ, "FASTRTPS_DEFAULT_PROFILES_FILE": str(PROFILE), "ROS_DOMAIN_ID": str(DOMAIN_ID)}
    code = ("import argparse, sys; from olsd_ros.cli import replay as r; p = argparse.ArgumentParser(); "
            "r.add_parser(p.add_subparsers()); a = p.parse_args(sys.argv[1:]); sys.exit(a.func(a))")
    proc = subprocess.Popen([sys.executable, "-c", code, "replay", str(kitti_bag), "--loop", "--rate", "5",
                             "--delay", "0", "--no-progress"], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    watcher = Node("olsd_replay_test_watch", context=ros_context)
    try:
        deadline = time.monotonic() + 30.0
        while watcher.count_publishers("/velodyne_points") == 0:  # the player is up
            assert time.monotonic() < deadline and proc.poll() is None, "the replay never came up"
            time.sleep(0.1)
        time.sleep(1.0)  # a few passes of the 1 s bag at 5x
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=60)
    finally:
        proc.kill()
        watcher.destroy_node()
    assert proc.returncode == 0, out
    assert "stopped by Ctrl-C" in out and "/velodyne_points" in out
