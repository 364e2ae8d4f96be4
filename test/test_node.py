"""The rclpy completion node: message builders, parameters, queue, input checks (no DDS), then the node over
real DDS in-process with a test-double pipeline, and the fail-fast start-up in a subprocess."""

from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml
from ros_helpers import PROFILE, ros_test_context

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.grid_cloud import grid_cloud
from olsd_ros.errors import OlsdError
from olsd_ros.grid.voxelize import occupancy, semantic_grid
from olsd_ros.models_dir import COMPLETION_MASK_MODE, COMPLETION_STEPS
from olsd_ros.node import messages, params
from olsd_ros.node.scan_input import Rejected, prepare
from olsd_ros.node.stats import Stats
from olsd_ros.node.worker import LatestQueue, Worker
from olsd_ros.options import DEFAULT_OPTIONS
from olsd_ros.spec import get_spec
from olsd_ros.taxonomy import IGNORE

pytestmark = pytest.mark.slow  # DDS: `make test-all`

REPO = Path(__file__).resolve().parents[1]

DOMAIN_ID = 1 + os.getpid() % 100
NAMESPACE = f"/olsd_test_{os.getpid()}"
KITTI = get_spec("kitti")
BUILDING = KITTI.taxonomy.class_names.index("building")


@dataclass
class FakeCompletion:
    grid: np.ndarray
    observed: np.ndarray
    timings_ms: dict[str, float]
    uncertainty: np.ndarray | None = None
    visibility: np.ndarray | None = None


class EchoPipeline:
    """Test double of CompletionPipeline: the "completion" is the voxelized input (unlabeled voxels -> building).

    Records the arguments of every call; `fail_next` makes the next call raise.
    """

    def __init__(self, spec=KITTI) -> None:
        self.spec = spec
        self.calls: list[dict] = []
        self.fail_next = False

    def complete(self, points, labels=None, opts=DEFAULT_OPTIONS, *, max_range=80.0, segment=True, refine=True):
        self.calls.append(dict(n=len(points), labels=labels, structure_steps=opts.structure_steps,
                               mask_mode=opts.mask_mode, max_range=max_range, conditioning=opts.conditioning,
                               guidance=opts.guidance, refine=refine))
        if self.fail_next:
            self.fail_next = False
            raise RuntimeError("injected pipeline failure")
        if labels is None:
            observed = occupancy(points, self.spec).astype(np.uint8) * np.uint8(IGNORE)
        else:
            observed = semantic_grid(points, labels, self.spec)
        grid = np.where(observed == IGNORE, np.uint8(BUILDING), observed)
        return FakeCompletion(grid, observed, {"voxelize": 1.0, "total": 2.0})

    def conditioning(self, mode):
        if mode not in ("auto", "blend"):
            raise OlsdError(f"conditioning {mode!r} needs a scan-conditioned structure model (test double)")
        return "blend"


def ros_cloud(cloud: pc2.PointCloud, frame_id: str = "velodyne", sec: int = 0):
    from std_msgs.msg import Header

    header = Header(frame_id=frame_id)
    header.stamp.sec = sec
    return messages.to_ros_cloud(cloud, header)


@pytest.fixture(scope="module")
def kitti_scan(kitti_seq) -> tuple[np.ndarray, np.ndarray]:
    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    return scan, sk.read_point_labels(kitti_seq / "labels" / "000000.label", len(scan))


# ------------------------------------------------------------------------------------------ messages


def small_grid() -> tuple[np.ndarray, np.ndarray]:
    grid = np.zeros(KITTI.grid, np.uint8)
    index = np.array([[0, 0, 0], [10, 20, 3], [255, 255, 31], [5, 5, 5]])
    grid[tuple(index.T)] = [9, 13, 13, IGNORE]
    return grid, index


def test_grid_cloud_layout_centres_labels_and_colours():
    grid, index = small_grid()
    msg = ros_cloud(grid_cloud(grid, KITTI), "velodyne", 7)
    assert msg.header.frame_id == "velodyne" and msg.header.stamp.sec == 7
    layout = [(f.name, f.offset, f.datatype, f.count) for f in msg.fields]
    assert layout == [("x", 0, pc2.FLOAT32, 1), ("y", 4, pc2.FLOAT32, 1), ("z", 8, pc2.FLOAT32, 1),
                      ("label", 12, pc2.UINT32, 1), ("rgb", 16, pc2.FLOAT32, 1)]
    assert (msg.point_step, msg.height, msg.width, msg.row_step) == (20, 1, 4, 80)
    rows = pc2.cloud_to_structured(msg)[0]
    order = np.lexsort(index.T[::-1])  # the cloud lists voxels x-outermost
    np.testing.assert_array_equal(np.column_stack([rows["x"], rows["y"], rows["z"]]),
                                  KITTI.voxel_centers(index[order]))
    labels = grid[tuple(index[order].T)]
    np.testing.assert_array_equal(rows["label"], labels)
    rgb = rows["rgb"].view(np.uint32)
    np.testing.assert_array_equal(np.column_stack([rgb >> 16, (rgb >> 8) & 255, rgb & 255]),
                                  KITTI.taxonomy.color_of(labels))


def test_semantic_markers_one_cube_list_per_class_after_deleteall():
    from visualization_msgs.msg import Marker

    grid, index = small_grid()
    header = ros_cloud(grid_cloud(grid, KITTI)).header
    markers = messages.semantic_markers(grid, KITTI, header).markers
    assert markers[0].action == Marker.DELETEALL
    assert [(m.ns, m.id, len(m.points)) for m in markers[1:]] == [("road", 9, 1), ("building", 13, 2),
                                                                     ("unlabeled", IGNORE, 1)]
    building = markers[2]
    assert building.type == Marker.CUBE_LIST and building.action == Marker.ADD
    assert building.scale.x == building.scale.y == building.scale.z == pytest.approx(KITTI.voxel_size)
    color = np.array([building.color.r, building.color.g, building.color.b]) * 255
    np.testing.assert_allclose(color, KITTI.taxonomy.colors[13], atol=1e-3)
    assert building.color.a == 1.0 and building.pose.orientation.w == 1.0
    points = np.array([[p.x, p.y, p.z] for p in building.points])
    np.testing.assert_allclose(points, KITTI.voxel_centers(index[1:3]), atol=1e-6)


def test_diagnostics_levels_and_latency_keys():
    from diagnostic_msgs.msg import DiagnosticStatus

    stats = Stats()
    level, message = messages.status_of(stats.snapshot(), "/cloud_in")
    assert level == DiagnosticStatus.WARN and "waiting" in message
    stats.completed({"total": 30.0, "latent": 10.0})
    stats.completed({"total": 10.0, "latent": 20.0})
    stats.completed({"total": 20.0, "latent": 30.0})
    array = messages.diagnostic_array(stats.snapshot(dropped=4), "n: c", "cpu", {"device": "cpu"}, "/c", None)
    status = array.status[0]
    values = {kv.key: kv.value for kv in status.values}
    assert status.level == DiagnosticStatus.OK and status.hardware_id == "cpu"
    assert values["total last ms"] == "20.0" and values["total median ms"] == "20.0"
    assert values["queue drops"] == "4" and values["scans processed"] == "3" and values["device"] == "cpu"
    stats.rejected("malformed", "truncated")
    assert messages.status_of(stats.snapshot(), "/c")[0] == DiagnosticStatus.WARN
    stats.failed("RuntimeError: boom")
    level, message = messages.status_of(stats.snapshot(), "/c")
    assert level == DiagnosticStatus.ERROR and message == "completion failed: RuntimeError: boom"


# ------------------------------------------------------------------------------------------ parameters


@pytest.mark.parametrize(("name", "value", "words"), [
    ("scene", "mars", "one of indoor, kitti"), ("device", "tpu", "auto, cpu, cuda"),
    ("mask_mode", "all", "occupied, tristate"), ("structure_steps", -1, ">= 0"), ("latent_steps", 5000, "<= 1000"),
    ("seed", -1, ">= 0"), ("max_range", -1.0, ">= 0.0"), ("max_range", float("nan"), "nan"),
    ("min_range", -0.5, ">= 0.0"),
    ("marker_rate_hz", 0.0, "> 0.0"), ("use_labels", "yes", "must be a bool"), ("structure_steps", 2.5, "int"),
])
def test_validation_rejects_bad_values_with_a_reason(name, value, words):
    reason = params.validate(name, value)
    assert reason and name in reason and words in reason


def test_defaults_are_valid_and_match_the_shipped_yaml():
    assert all(params.validate(p.name, p.default) is None for p in params.PARAMS)
    shipped = yaml.safe_load((REPO / "launch_configs" / "completion.yaml").read_text())
    assert shipped == {"completion_node": {"ros__parameters": {p.name: p.default for p in params.PARAMS}}}
    desc = params.descriptor(params.SPECS["structure_steps"])
    assert desc.integer_range[0].from_value == 0 and desc.description  # 0: the model dir's default
    assert params.descriptor(params.SPECS["scene"]).read_only


def test_rviz_config_shows_the_node_outputs_in_the_sensor_frame():
    rviz = yaml.safe_load((REPO / "launch_configs" / "olsd.rviz").read_text())["Visualization Manager"]
    assert rviz["Global Options"]["Fixed Frame"] == "velodyne"
    topics = {d["Topic"]["Value"]: d for d in rviz["Displays"] if "Topic" in d}
    for topic in ("/completion_node/semantic_markers", "/completion_node/completed_map"):
        assert topics[topic]["Topic"]["Durability Policy"] == "Transient Local" and topics[topic]["Enabled"]
    assert topics["/completion_node/completed_map"]["Color Transformer"] == "RGB8"
    assert topics["/velodyne_points"]["Topic"]["Reliability Policy"] == "Best Effort"


# ------------------------------------------------------------------------------------------ queue


def test_latest_queue_keeps_the_newest_and_counts_drops():
    queue: LatestQueue[int] = LatestQueue(1)
    assert [queue.put(i) for i in range(5)] == [False, True, True, True, True]
    assert queue.dropped == 4 and len(queue) == 1 and queue.get(0) == 4 and queue.get(0.01) is None
    two: LatestQueue[int] = LatestQueue(2)
    for i in range(5):
        two.put(i)
    assert (two.get(), two.get(), two.dropped) == (3, 4, 3)
    two.clear()
    assert two.dropped == 0


def test_worker_handles_items_then_idles_and_stops():
    queue: LatestQueue[int] = LatestQueue(4)
    seen, idle = [], threading.Event()
    worker = Worker(queue, seen.append, idle.set, poll_s=0.01)
    for i in range(3):
        queue.put(i)
    worker.start()
    assert idle.wait(5)
    assert seen == [0, 1, 2]
    assert worker.stop() and queue.get(1) is None


# ------------------------------------------------------------------------------------------ input checks


def valid_cloud(n: int = 50, labels: np.ndarray | None = None) -> pc2.PointCloud:
    rng = np.random.default_rng(0)
    scan = np.column_stack([rng.uniform(1, 40, n), rng.uniform(-20, 20, n), rng.uniform(-1.5, 2, n),
                            rng.uniform(0, 1, n)]).astype(np.float32)
    return pc2.pack_columns(pc2.kitti_columns(scan, labels))


def test_prepare_maps_raw_labels_and_filters_range():
    raw = np.full(50, 40 | (7 << 16), np.uint32)  # road, instance 7
    scan = prepare(ros_cloud(valid_cloud(labels=raw)), KITTI, use_labels=True, max_range=25.0)
    assert scan.frame_id == "velodyne" and scan.num_received == 50
    assert 0 < len(scan.points) < 50 and (np.linalg.norm(scan.points, axis=1) <= 25).all()
    assert scan.labels.dtype == np.uint8 and (scan.labels == 9).all() and len(scan.labels) == len(scan.points)
    unlabeled = prepare(ros_cloud(valid_cloud(labels=raw)), KITTI, use_labels=False, max_range=0.0, frame_override="x")
    assert unlabeled.labels is None and len(unlabeled.points) == 50 and unlabeled.frame_id == "x"
    body = prepare(ros_cloud(valid_cloud(labels=raw)), KITTI, use_labels=True, max_range=0.0, min_range=15.0)
    rng = np.linalg.norm(body.points, axis=1)
    assert 0 < len(body.points) < 50 and (rng > 15).all() and len(body.labels) == len(body.points)


def _truncated() -> pc2.PointCloud:
    cloud = valid_cloud()
    return dataclasses.replace(cloud, data=cloud.data[:-3])


def _float_labels() -> pc2.PointCloud:
    cloud = valid_cloud()
    return pc2.pack_columns([*pc2.kitti_columns(pc2.read_points(cloud).scan()),
                             pc2.Column("label", np.ones(50, np.float32), pc2.FLOAT32)])


@pytest.mark.parametrize(("make", "reason", "words"), [
    (_truncated, "malformed", "truncated"),
    (lambda: pc2.pack_columns([("x", [1.0], pc2.FLOAT32), ("y", [1.0], pc2.FLOAT32)]), "malformed", "'z'"),
    (lambda: valid_cloud(0), "empty", "no points"),
    (lambda: pc2.pack_columns(pc2.kitti_columns(np.full((9, 4), np.nan, np.float32))), "non_finite", "9 points"),
    (lambda: pc2.pack_columns(pc2.kitti_columns(np.full((3, 4), 90.0, np.float32))), "out_of_range", "max_range"),
    (lambda: pc2.pack_columns(pc2.kitti_columns(np.full((3, 4), -30.0, np.float32))), "outside_volume", "kitti"),
    (_float_labels, "bad_labels", "integer"),
    (lambda: valid_cloud(labels=np.full(50, 1234, np.uint32)), "bad_labels", "1234"),
])
def test_prepare_rejects_bad_clouds_with_a_reason(make, reason, words):
    with pytest.raises(Rejected) as info:
        prepare(ros_cloud(make()), KITTI, use_labels=True, max_range=80.0)
    assert info.value.reason == reason and words in str(info.value)


def test_prepare_ignores_an_odd_label_field_without_use_labels_and_needs_a_frame():
    assert prepare(ros_cloud(_float_labels()), KITTI, use_labels=False, max_range=0.0).labels is None
    with pytest.raises(Rejected, match="frame_id"):
        prepare(ros_cloud(valid_cloud(), frame_id=""), KITTI, use_labels=True, max_range=0.0)


# ------------------------------------------------------------------------------------------ over DDS


@pytest.fixture(scope="module")
def ros_context():
    """An rclpy context on a domain of our own, with the large-message Fast DDS profile."""
    with ros_test_context(DOMAIN_ID) as context:
        yield context


class Harness:
    """The node under test plus a client node (publisher, latched subscribers, reset client), spun in a thread."""

    def __init__(self, context) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Odometry
        from rclpy.executors import MultiThreadedExecutor
        from rclpy.node import Node
        from rclpy.qos import qos_profile_sensor_data
        from sensor_msgs.msg import PointCloud2
        from std_srvs.srv import Empty
        from visualization_msgs.msg import MarkerArray

        from olsd_ros.node.completion_node import LATCHED, CompletionNode

        self.pipeline = EchoPipeline()
        self.node = CompletionNode(lambda model_dir, device: self.pipeline, context=context, namespace=NAMESPACE)
        self.client = Node("olsd_test_client", context=context, namespace=NAMESPACE)
        prefix = f"{NAMESPACE}/completion_node"
        self.clouds, self.markers, self.diagnostics, self.fused = [], [], [], []
        self.publisher = self.client.create_publisher(PointCloud2, f"{NAMESPACE}/cloud_in", qos_profile_sensor_data)
        self.odom = self.client.create_publisher(Odometry, f"{prefix}/odom", 50)
        self.client.create_subscription(PointCloud2, f"{prefix}/fused_map", self.fused.append, LATCHED)
        self.client.create_subscription(PointCloud2, f"{prefix}/completed_map", self.clouds.append, LATCHED)
        self.client.create_subscription(MarkerArray, f"{prefix}/semantic_markers", self.markers.append, LATCHED)
        self.client.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 10)
        self.reset_client = self.client.create_client(Empty, f"{prefix}/reset")
        self.executor = MultiThreadedExecutor(num_threads=2, context=context)
        self.executor.add_node(self.node)
        self.executor.add_node(self.client)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _on_diagnostics(self, msg) -> None:
        ours = [s for s in msg.status if s.name == "completion_node: semantic completion"
                and {kv.key: kv.value for kv in s.values}.get("input topic") == f"{NAMESPACE}/cloud_in"]
        self.diagnostics.extend(ours)

    def last_values(self) -> dict[str, str]:
        return {kv.key: kv.value for kv in self.diagnostics[-1].values} if self.diagnostics else {}

    def send_until(self, msg, answered: Callable[[], bool], timeout: float = 20.0) -> None:
        """Publish `msg` every 0.5 s (the first best-effort message after discovery may be lost) until answered."""
        deadline, next_send = time.monotonic() + timeout, 0.0
        while not answered():
            assert time.monotonic() < deadline, "no answer from the node in time"
            if time.monotonic() >= next_send:
                self.publisher.publish(msg)
                next_send = time.monotonic() + 0.5
            time.sleep(0.02)

    def answer(self, sec: int):
        return next((c for c in self.clouds if c.header.stamp.sec == sec), None)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.close()
        self.node.destroy_node()
        self.client.destroy_node()


@pytest.fixture(scope="module")
def harness(ros_context):
    h = Harness(ros_context)
    yield h
    h.close()


def wait_until(predicate: Callable[[], bool], timeout: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


def test_node_completes_a_real_kitti_scan(harness, kitti_scan):
    from diagnostic_msgs.msg import DiagnosticStatus
    from visualization_msgs.msg import Marker

    scan, raw = kitti_scan
    msg = ros_cloud(pc2.pack_columns(pc2.kitti_columns(scan, raw)), "velodyne", 100)
    msg.header.stamp.nanosec = 5
    harness.send_until(msg, lambda: harness.answer(100) is not None)
    cloud = harness.answer(100)
    assert cloud.header.frame_id == "velodyne" and cloud.header.stamp.nanosec == 5
    assert [f.name for f in cloud.fields] == ["x", "y", "z", "label", "rgb"] and cloud.point_step == 20
    expected = EchoPipeline().complete(*_prepared(msg)).grid
    assert cloud.width * cloud.height == np.count_nonzero(expected) > 1000
    call = harness.pipeline.calls[-1]
    assert call["labels"] is not None and call["mask_mode"] == COMPLETION_MASK_MODE
    assert call["structure_steps"] == COMPLETION_STEPS
    assert wait_until(lambda: any(len(m.markers) > 1 for m in harness.markers))
    markers = next(m for m in harness.markers if len(m.markers) > 1).markers
    assert markers[0].action == Marker.DELETEALL and {"road", "building", "car"} <= {m.ns for m in markers[1:]}
    assert sum(len(m.points) for m in markers[1:]) == np.count_nonzero(expected)
    assert wait_until(lambda: "total median ms" in harness.last_values(), timeout=5)
    values = harness.last_values()
    assert {"read_cloud last ms", "voxelize last ms", "publish median ms", "end_to_end last ms"} <= set(values)
    assert values["device"] == "cpu" and int(values["scans processed"]) >= 1
    assert harness.diagnostics[-1].level == DiagnosticStatus.OK


def _prepared(msg) -> tuple[np.ndarray, np.ndarray | None]:
    scan = prepare(msg, KITTI, use_labels=True, max_range=0.0)
    return scan.points, scan.labels


def test_bad_clouds_and_pipeline_errors_are_reported_and_the_node_keeps_serving(harness):
    from diagnostic_msgs.msg import DiagnosticStatus

    bad = ros_cloud(_truncated(), "velodyne", 200)
    harness.send_until(bad, lambda: int(harness.last_values().get("rejected malformed", 0)) >= 1)
    values = harness.last_values()
    assert "truncated" in values["last rejection"] and harness.diagnostics[-1].level == DiagnosticStatus.WARN
    harness.pipeline.fail_next = True
    harness.send_until(ros_cloud(valid_cloud(), "velodyne", 201), lambda: harness.answer(201) is not None)
    assert wait_until(lambda: int(harness.last_values().get("pipeline errors", 0)) >= 1, timeout=5)
    assert "injected pipeline failure" in harness.last_values()["last error"]


def test_runtime_parameter_changes_are_validated(harness):
    from rclpy.parameter import Parameter

    node = harness.node
    refused = node.set_parameters([Parameter("mask_mode", value="bogus"), Parameter("scene", value="indoor")])
    assert not refused[0].successful and "occupied, tristate" in refused[0].reason
    assert not refused[1].successful and "read-only" in refused[1].reason
    assert not node.set_parameters([Parameter("structure_steps", value=2.5)])[0].successful
    assert all(r.successful for r in node.set_parameters([Parameter("structure_steps", value=4),
                                                          Parameter("mask_mode", value="occupied")]))
    refused = node.set_parameters([Parameter("conditioning", value="learned")])[0]
    assert not refused.successful and "scan-conditioned" in refused.reason
    harness.send_until(ros_cloud(valid_cloud(), "velodyne", 300), lambda: harness.answer(300) is not None)
    call = harness.pipeline.calls[-1]
    assert call["structure_steps"] == 4 and call["mask_mode"] == "occupied" and call["conditioning"] == "auto"
    assert call["max_range"] == np.inf  # max_range:=0 is "no limit" all the way to the ray carving
    assert call["refine"] is True
    assert all(r.successful for r in node.set_parameters([Parameter("max_range", value=120.0),
                                                          Parameter("guidance", value=2.0),
                                                          Parameter("refine", value=False)]))
    harness.send_until(ros_cloud(valid_cloud(), "velodyne", 301), lambda: harness.answer(301) is not None)
    call = harness.pipeline.calls[-1]
    assert call["max_range"] == 120.0 and call["guidance"] == 2.0 and call["refine"] is False
    full = call["n"]
    assert node.set_parameters([Parameter("min_range", value=15.0)])[0].successful
    harness.send_until(ros_cloud(valid_cloud(), "velodyne", 302), lambda: harness.answer(302) is not None)
    assert 0 < harness.pipeline.calls[-1]["n"] < full  # the near returns (the robot's body) never reach the pipeline
    assert node.set_parameters([Parameter("min_range", value=0.0)])[0].successful  # the harness is shared


def test_reset_clears_outputs_and_counters(harness):
    from std_srvs.srv import Empty
    from visualization_msgs.msg import Marker

    assert harness.reset_client.wait_for_service(timeout_sec=10)
    n_clouds, n_markers = len(harness.clouds), len(harness.markers)
    future = harness.reset_client.call_async(Empty.Request())
    assert wait_until(future.done)
    assert wait_until(lambda: any(c.width == 0 for c in harness.clouds[n_clouds:]))
    assert wait_until(lambda: any(len(m.markers) == 1 and m.markers[0].action == Marker.DELETEALL
                                  for m in harness.markers[n_markers:]))
    assert wait_until(lambda: harness.last_values().get("scans processed") == "0", timeout=5)
    assert harness.last_values()["rejected"] == "0" and harness.last_values()["queue drops"] == "0"


def odometry(sec: float, x: float, frame: str = "odom"):
    from nav_msgs.msg import Odometry

    msg = Odometry()
    msg.header.frame_id, msg.child_frame_id = frame, "velodyne"
    msg.header.stamp.sec, msg.header.stamp.nanosec = int(sec), int(round((sec % 1) * 1e9))
    msg.pose.pose.position.x = x
    msg.pose.pose.orientation.w = 1.0
    return msg


def test_fused_map_in_the_odom_frame_from_odometry_and_what_has_no_pose(harness):
    from std_srvs.srv import Empty

    for t in np.arange(499.0, 501.01, 0.1):  # the sensor drives along x at 2 m/s
        harness.odom.publish(odometry(t, 2.0 * (t - 499.0)))
    assert wait_until(lambda: len(harness.node.poses.buffer) >= 21)
    cloud = valid_cloud()
    n_fused = len(harness.fused)
    harness.send_until(ros_cloud(cloud, "velodyne", 500), lambda: harness.answer(500) is not None)
    assert wait_until(lambda: any(m.width > 0 for m in harness.fused[n_fused:]), timeout=10)
    fused = next(m for m in harness.fused[n_fused:] if m.width > 0)
    assert fused.header.frame_id == "odom"
    assert [f.name for f in fused.fields] == ["x", "y", "z", "label", "rgb", "confidence"]
    rows = pc2.cloud_to_structured(fused)[0]
    expected = EchoPipeline().complete(*_prepared(ros_cloud(cloud, "velodyne", 500))).grid
    centres = KITTI.voxel_centers(np.argwhere(expected)) + np.float32([2.0, 0.0, 0.0])  # pose at 500 s: x = 2 m
    got = np.column_stack([rows["x"], rows["y"], rows["z"]])
    assert len(got) == len(centres)
    np.testing.assert_allclose(got[np.lexsort(got.T[::-1])], centres[np.lexsort(centres.T[::-1])], atol=1e-4)
    assert (rows["label"] == BUILDING).all() and ((rows["confidence"] > 0) & (rows["confidence"] < 1)).all()

    harness.send_until(ros_cloud(cloud, "velodyne", 600), lambda: harness.answer(600) is not None)  # no odometry
    assert wait_until(lambda: int(harness.last_values().get("fusion skipped (no pose)", 0)) >= 1, timeout=5)
    assert "outside the odometry received" in harness.last_values()["last fusion issue"]
    harness.odom.publish(odometry(601.0, 0.0, frame="map"))
    assert wait_until(lambda: harness.node.poses.rejected >= 1)
    assert wait_until(lambda: int(harness.last_values().get("odometry messages ignored", 0)) >= 1, timeout=5)

    n_fused = len(harness.fused)
    future = harness.reset_client.call_async(Empty.Request())
    assert wait_until(future.done)
    assert wait_until(lambda: any(m.width == 0 for m in harness.fused[n_fused:]))
    assert wait_until(lambda: harness.last_values().get("fused scans") == "0", timeout=5)


def test_bad_start_up_parameters_and_wrong_models_fail_fast(ros_context):
    from rclpy.parameter import Parameter

    from olsd_ros.node.completion_node import CompletionNode

    with pytest.raises(OlsdError, match="mask_mode must be one of occupied, tristate"):
        CompletionNode(lambda m, d: EchoPipeline(), context=ros_context, namespace=NAMESPACE + "_bad",
                       parameter_overrides=[Parameter("mask_mode", value="everything")])
    with pytest.raises(OlsdError, match="needs a scan-conditioned structure model"):
        CompletionNode(lambda m, d: EchoPipeline(), context=ros_context, namespace=NAMESPACE + "_bad",
                       parameter_overrides=[Parameter("conditioning", value="both")])
    with pytest.raises(OlsdError, match="for scene 'indoor'"):
        CompletionNode(lambda m, d: EchoPipeline(get_spec("indoor")), context=ros_context,
                       namespace=NAMESPACE + "_bad")


def test_main_exits_1_naming_the_missing_stages():
    env = {**os.environ, "FASTRTPS_DEFAULT_PROFILES_FILE": str(PROFILE), "ROS_DOMAIN_ID": str(DOMAIN_ID)}
    code = ("import sys; from olsd_ros.node.completion_node import main; "
            "sys.exit(main(['--ros-args', '-p', 'model_dir:=/nonexistent']))")
    result = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60)
    assert result.returncode == 1, result.stderr
    assert "FATAL" in result.stderr and "/nonexistent lacks the stage(s) vae, structure, latent" in result.stderr


def test_main_serves_until_sigint_then_exits_0():
    env = {**os.environ, "FASTRTPS_DEFAULT_PROFILES_FILE": str(PROFILE), "ROS_DOMAIN_ID": str(DOMAIN_ID)}
    code = ("import sys, types; import olsd_ros.node.completion_node as c; "
            "c.load_pipeline = lambda model_dir, device: types.SimpleNamespace(spec=c.get_spec('kitti'), "
            "conditioning=lambda mode: 'blend'); "
            f"sys.exit(c.main(['--ros-args', '-r', '__ns:={NAMESPACE}_main']))")
    proc = subprocess.Popen([sys.executable, "-c", code], env=env, stderr=subprocess.PIPE, text=True)
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(proc.stderr), daemon=True)
    reader.start()
    try:
        assert wait_until(lambda: any("ready:" in line for line in lines), timeout=30), "".join(lines)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=15) == 0
    finally:
        proc.kill()
    reader.join(5)
    assert "Traceback" not in "".join(lines)
