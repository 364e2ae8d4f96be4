"""`completion_node` as a separate process with the real pipeline (tiny models), over real DDS: a real KITTI scan
in, `~/completed_map` and `~/semantic_markers` out, `~/reset` answered, SIGINT -> exit 0; and the same node
from a colcon install space (`lib/olsd_ros/completion_node`, what `ros2 run` starts)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from test_colcon_build import SKIP

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data import semantickitti as sk
from olsd_ros.node.process import large_data_profile, node_command, node_process
from olsd_ros.spec import get_spec

pytestmark = pytest.mark.slow  # DDS: `make test-all`

REPO = Path(__file__).resolve().parents[1]
PROFILE = large_data_profile()
DOMAIN_ID = 101 + os.getpid() % 100
KITTI = get_spec("kitti")
STAMP = (1234, 5678)
ANSWER_TIMEOUT_S = 90.0
RESEND_S = 3.0


@pytest.fixture(scope="module", autouse=True)
def large_data_profile() -> Iterator[None]:
    """The Fast DDS large-data profile for this process's participants too (restored afterwards)."""
    saved = os.environ.get("FASTRTPS_DEFAULT_PROFILES_FILE")
    os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(PROFILE)
    yield
    if saved is None:
        del os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"]
    else:
        os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = saved


@pytest.fixture(scope="module")
def models(tiny_models) -> Path:
    return tiny_models


@pytest.fixture(scope="module")
def scan_msg(kitti_seq) -> Any:
    """Scan 000000 of the real sequence with its point labels, as a PointCloud2 in frame `velodyne`."""
    from std_msgs.msg import Header

    from olsd_ros.node.messages import to_ros_cloud

    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    labels = sk.read_point_labels(kitti_seq / "labels" / "000000.label", len(scan))
    header = Header(frame_id="velodyne")
    header.stamp.sec, header.stamp.nanosec = STAMP
    return to_ros_cloud(pc2.pack_columns(pc2.kitti_columns(scan, labels)), header)


@contextmanager
def running_node(executable: list[str], models: Path, domain: int, log: Path,
                 env: dict[str, str] | None = None) -> Iterator[subprocess.Popen]:
    """The node `executable` with `models`, 2 + 2 steps, on `domain` (olsd_ros.node.process); exit code 0 after
    SIGINT."""
    command = node_command(models, "/velodyne_points", {"structure_steps": 2, "latent_steps": 2}, executable)
    with node_process(command, domain, log, {"OMP_NUM_THREADS": "1", **(env or {})}, cwd=log.parent) as proc:
        yield proc
    assert proc.returncode == 0, f"node exit code {proc.returncode}:\n{log.read_text()[-3000:]}"


class Probe:
    """A test node in its own rclpy context on `domain`: publishes scans, collects the node's outputs."""

    def __init__(self, domain: int, proc: subprocess.Popen, log: Path) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import qos_profile_sensor_data
        from sensor_msgs.msg import PointCloud2
        from visualization_msgs.msg import MarkerArray

        from olsd_ros.node.completion_node import LATCHED

        self.proc, self.log = proc, log
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node("olsd_process_probe", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.clouds: list[Any] = []
        self.markers: list[Any] = []
        self.publisher = self.node.create_publisher(PointCloud2, "/velodyne_points", qos_profile_sensor_data)
        self.node.create_subscription(PointCloud2, "/completion_node/completed_map", self.clouds.append, LATCHED)
        self.node.create_subscription(MarkerArray, "/completion_node/semantic_markers", self.markers.append, LATCHED)

    def spin_until(self, done: Callable[[], bool], timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while not done() and time.monotonic() < deadline:
            assert self.proc.poll() is None, f"node exited {self.proc.returncode}:\n{self.log.read_text()[-3000:]}"
            self.executor.spin_once(timeout_sec=0.05)
        return done()

    def answered(self) -> bool:
        return any((c.header.stamp.sec, c.header.stamp.nanosec) == STAMP for c in self.clouds)

    def send_until_answered(self, msg: Any) -> Any:
        """Publish `msg` once the node subscribes, re-sent every RESEND_S s (the first may be lost after
        discovery; a re-send while the node is busy only replaces the queued copy) until its completed_map."""
        assert self.spin_until(lambda: self.publisher.get_subscription_count() > 0, 60), "node never subscribed"
        deadline = time.monotonic() + ANSWER_TIMEOUT_S
        while not self.answered() and time.monotonic() < deadline:
            self.publisher.publish(msg)
            self.spin_until(self.answered, RESEND_S)
        assert self.answered(), f"no completed_map within {ANSWER_TIMEOUT_S} s:\n{self.log.read_text()[-3000:]}"
        return next(c for c in self.clouds if (c.header.stamp.sec, c.header.stamp.nanosec) == STAMP)

    def reset(self) -> None:
        from std_srvs.srv import Empty

        client = self.node.create_client(Empty, "/completion_node/reset")
        assert client.wait_for_service(timeout_sec=10), "~/reset not offered"
        future = client.call_async(Empty.Request())
        assert self.spin_until(future.done, 10) and future.result() is not None, "~/reset not answered"

    def close(self) -> None:
        self.node.destroy_node()
        self.context.try_shutdown()


@contextmanager
def probe(domain: int, proc: subprocess.Popen, log: Path) -> Iterator[Probe]:
    p = Probe(domain, proc, log)
    try:
        yield p
    finally:
        p.close()


def check_completed_map(cloud: Any) -> np.ndarray:
    """Frame, fields and classes of a completed_map from the scan; its labels."""
    assert cloud.header.frame_id == "velodyne"
    assert [f.name for f in cloud.fields] == ["x", "y", "z", "label", "rgb"]
    points = pc2.read_points(cloud)
    assert len(points) > 0 and points.label is not None
    assert ((points.label >= 1) & (points.label < KITTI.num_classes)).all()
    assert ((points.xyz >= KITTI.lower) & (points.xyz <= KITTI.upper)).all()
    return points.label


def test_node_process_completes_a_real_scan(models, scan_msg, tmp_path):
    cmd = [sys.executable, "-m", "olsd_ros.node.completion_node"]
    log = tmp_path / "node.log"
    with running_node(cmd, models, DOMAIN_ID, log) as proc, \
            probe(DOMAIN_ID, proc, log) as p:
        labels = check_completed_map(p.send_until_answered(scan_msg))
        assert p.spin_until(lambda: any(m.markers[1:] for m in p.markers), 20), "no semantic_markers"
        markers = next(m for m in p.markers if m.markers[1:])
        assert markers.markers[0].action == markers.markers[0].DELETEALL
        cubes = markers.markers[1:]
        assert all((m.header.frame_id, m.header.stamp.sec, m.header.stamp.nanosec) == ("velodyne", *STAMP)
                   for m in cubes)
        assert {m.id for m in cubes} == set(np.unique(labels).tolist())
        assert {m.ns for m in cubes} <= set(KITTI.taxonomy.class_names)
        count = len(p.clouds)
        p.reset()
        assert p.spin_until(lambda: len(p.clouds) > count, 10), "reset did not publish an empty map"
        assert p.clouds[-1].width * p.clouds[-1].height == 0


def test_colcon_installed_node_serves(models, scan_msg, tmp_path):
    src = tmp_path / "src" / "olsd_ros"
    shutil.copytree(REPO, src, ignore=SKIP)
    colcon = Path(sys.executable).parent / "colcon"
    build = subprocess.run([str(colcon), "--log-base", "log", "build", "--base-paths", "src"], cwd=tmp_path,
                           capture_output=True, text=True, timeout=300)
    assert build.returncode == 0, build.stdout + build.stderr
    prefix = tmp_path / "install" / "olsd_ros"
    site = next((prefix / "lib").glob("python3*/site-packages"))
    cmd = [str(prefix / "lib" / "olsd_ros" / "completion_node")]
    domain, log = DOMAIN_ID + 1, tmp_path / "node.log"
    with running_node(cmd, models, domain, log, {"PYTHONPATH": str(site)}) as proc, probe(domain, proc, log) as p:
        check_completed_map(p.send_until_answered(scan_msg))
