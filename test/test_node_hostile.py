"""Hostile input over real DDS: malformed clouds into a running `completion_node` process (tiny models), each
rejected with its reason in /diagnostics and the log, a 2,000,000-point cloud completed, then a real scan
answered; and the frame policy and log throttle without DDS."""

from __future__ import annotations

import dataclasses
import os
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from ros_helpers import PROFILE
from test_node_process import STAMP, Probe, check_completed_map, running_node

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data import semantickitti as sk
from olsd_ros.node.scan_input import Rejected, output_frame, prepare
from olsd_ros.node.stats import LogThrottle
from olsd_ros.spec import get_spec

pytestmark = pytest.mark.slow  # DDS: `make test-all`

DOMAIN_ID = 202 + os.getpid() % 3  # test_node 1..100, test_node_process 101..201, test_replay 205..229, soak 230..
KITTI = get_spec("kitti")
DIAG_NAME = "completion_node: semantic completion"
BIG_POINTS = 2_000_000
BIG_STAMP = (4321, 1)
BIG_TIMEOUT_S = 90.0
"""The 2 M-point cloud (32 MB) must be answered within this: about 3 s of decoding and completion on this
CPU with the tiny models, the rest is slack for a busy 2-core machine."""
REJECT_TIMEOUT_S = 20.0
RESEND_S = 2.0


def header(frame_id: str = "velodyne", stamp: tuple[int, int] = (0, 0)) -> Any:
    from std_msgs.msg import Header

    h = Header(frame_id=frame_id)
    h.stamp.sec, h.stamp.nanosec = stamp
    return h


def small_scan(n: int = 500) -> np.ndarray:
    rng = np.random.default_rng(1)
    return np.column_stack([rng.uniform(2, 40, n), rng.uniform(-20, 20, n), rng.uniform(-1.5, 2, n),
                            rng.uniform(0, 1, n)]).astype(np.float32)


def ros_cloud(cloud: pc2.PointCloud, frame_id: str = "velodyne", stamp: tuple[int, int] = (0, 0)) -> Any:
    from olsd_ros.node.messages import to_ros_cloud

    return to_ros_cloud(cloud, header(frame_id, stamp))


def valid(frame_id: str = "velodyne") -> Any:
    return ros_cloud(pc2.pack_columns(pc2.kitti_columns(small_scan())), frame_id)


def mutated(**changes: Any) -> Any:
    msg = valid()
    for name, value in changes.items():
        setattr(msg, name, value)
    return msg


def no_z() -> Any:
    scan = small_scan()
    return ros_cloud(pc2.pack_columns([pc2.Column("x", scan[:, 0], pc2.FLOAT32),
                                       pc2.Column("y", scan[:, 1], pc2.FLOAT32),
                                       pc2.Column("intensity", scan[:, 3], pc2.FLOAT32)]))


def unknown_datatype() -> Any:
    msg = valid()
    msg.fields[3].datatype = 9  # intensity: not one of INT8..FLOAT64
    return msg


def non_finite() -> Any:
    scan = small_scan(200)
    scan[:100, :3], scan[100:, 0] = np.nan, np.inf
    return ros_cloud(pc2.pack_columns(pc2.kitti_columns(scan)))


@dataclasses.dataclass(frozen=True)
class Case:
    """A hostile cloud, the rejection reason the node must count and words its message must contain."""

    name: str
    make: Callable[[], Any]
    reason: str
    words: str


CASES = (
    Case("no z field", no_z, "malformed", "'z'"),
    Case("truncated data", lambda: mutated(data=bytes(valid().data)[:-7]), "malformed", "truncated"),
    Case("wrong point_step", lambda: mutated(point_step=12), "malformed", "point_step 12"),
    Case("unknown datatype", unknown_datatype, "malformed", "datatype 9"),
    Case("height x width mismatch", lambda: mutated(height=2), "malformed", "height 2"),
    Case("NaN/inf-only points", non_finite, "non_finite", "all 200 points have NaN or infinite"),
    Case("empty cloud", lambda: ros_cloud(pc2.pack_columns(pc2.kitti_columns(small_scan(0)))), "empty", "no points"),
    Case("empty frame_id", lambda: valid(""), "no_frame", "frame_id is empty"),
    Case("frame_id with a leading /", lambda: valid("/velodyne"), "bad_frame", "starts with '/'"),
    Case("frame_id with a newline", lambda: valid("velodyne\n"), "bad_frame", "control characters"),
)


def big_cloud() -> Any:
    """2,000,000 points (32 MB) spread over and beyond the KITTI volume: valid but huge."""
    rng = np.random.default_rng(2)
    scan = np.column_stack([rng.uniform(-60, 60, BIG_POINTS), rng.uniform(-60, 60, BIG_POINTS),
                            rng.uniform(-3, 3, BIG_POINTS), rng.uniform(0, 1, BIG_POINTS)]).astype(np.float32)
    return ros_cloud(pc2.pack_columns(pc2.kitti_columns(scan)), "velodyne", BIG_STAMP)


class HostileProbe(Probe):
    """The process probe plus the node's /diagnostics values."""

    def __init__(self, domain: int, proc: Any, log: Path) -> None:
        from diagnostic_msgs.msg import DiagnosticArray

        super().__init__(domain, proc, log)
        self.diagnostics: list[dict[str, str]] = []
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 10)

    def _on_diagnostics(self, msg: Any) -> None:
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if status.name == DIAG_NAME and values.get("input topic") == "/velodyne_points":
                self.diagnostics.append(values)

    def last(self) -> dict[str, str]:
        return self.diagnostics[-1] if self.diagnostics else {}

    def rejected(self, reason: str) -> int:
        return int(self.last().get(f"rejected {reason}", 0))

    def send_until(self, msg: Any, done: Callable[[], bool], timeout: float) -> bool:
        """Publish `msg` every RESEND_S s (best effort: a copy may be lost) until `done()`."""
        assert self.spin_until(lambda: self.publisher.get_subscription_count() > 0, 60), "node never subscribed"
        deadline = time.monotonic() + timeout
        while not done() and time.monotonic() < deadline:
            self.publisher.publish(msg)
            self.spin_until(done, RESEND_S)
        return done()

    def send_until_rejected(self, case: Case) -> str:
        """Send the case's cloud until /diagnostics count one more `case.reason`; the last rejection then."""
        before = self.rejected(case.reason)

        def done() -> bool:
            return self.rejected(case.reason) > before and self.last()["last rejection"].startswith(case.reason)

        assert self.send_until(case.make(), done, REJECT_TIMEOUT_S), (
            f"{case.name}: no '{case.reason}' rejection in /diagnostics (last {self.last()}):\n"
            f"{self.log.read_text()[-3000:]}")
        return self.last()["last rejection"]

    def answer(self, stamp: tuple[int, int]) -> Any:
        return next((c for c in self.clouds if (c.header.stamp.sec, c.header.stamp.nanosec) == stamp), None)


@contextmanager
def hostile_probe(proc: Any, log: Path) -> Iterator[HostileProbe]:
    p = HostileProbe(DOMAIN_ID, proc, log)
    try:
        yield p
    finally:
        p.close()


@pytest.fixture(scope="module")
def models(tiny_models) -> Path:
    return tiny_models


@pytest.fixture(scope="module")
def scan_msg(kitti_seq) -> Any:
    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    labels = sk.read_point_labels(kitti_seq / "labels" / "000000.label", len(scan))
    return ros_cloud(pc2.pack_columns(pc2.kitti_columns(scan, labels)), "velodyne", STAMP)


@pytest.fixture
def large_data_profile(monkeypatch) -> None:
    """This process's participants use the large-data Fast DDS profile too (32 MB fits its SHM segment)."""
    monkeypatch.setenv("FASTRTPS_DEFAULT_PROFILES_FILE", str(PROFILE))


def test_hostile_clouds_are_rejected_with_reasons_and_the_node_keeps_serving(models, scan_msg, tmp_path,
                                                                             large_data_profile):
    cmd = [sys.executable, "-m", "olsd_ros.node.completion_node"]
    log = tmp_path / "node.log"
    with running_node(cmd, models, DOMAIN_ID, log) as proc, hostile_probe(proc, log) as p:
        reasons = {case.name: p.send_until_rejected(case) for case in CASES}
        for case in CASES:
            assert case.words in reasons[case.name], f"{case.name}: reason {reasons[case.name]!r}"
        start, processed = time.monotonic(), int(p.last()["scans processed"])
        assert p.send_until(big_cloud(), lambda: p.answer(BIG_STAMP) is not None, BIG_TIMEOUT_S), (
            f"the {BIG_POINTS}-point cloud was not answered:\n{log.read_text()[-3000:]}")
        answered_s = time.monotonic() - start
        assert p.answer(BIG_STAMP).width > 0
        assert p.spin_until(lambda: int(p.last()["scans processed"]) > processed, 5)
        print(f"\n{BIG_POINTS} points answered {answered_s:.1f} s after the first send; node: read_cloud "
              f"{p.last()['read_cloud last ms']} ms, end_to_end {p.last()['end_to_end last ms']} ms")
        check_completed_map(p.send_until_answered(scan_msg))
        assert p.last()["pipeline errors"] == "0"
        text = log.read_text()
    for case in CASES:
        assert f"cloud rejected ({case.reason}): " in text and case.words in text, case.name
    for name, reason in reasons.items():
        print(f"{name}: {reason}")


# ------------------------------------------------------------------------------------------ no DDS


def test_frame_parameter_overrides_a_different_cloud_frame_with_a_warning():
    assert output_frame("velodyne", "") == ("velodyne", "")
    assert output_frame("", "velodyne") == ("velodyne", "")
    frame, warning = output_frame("/os_sensor", "velodyne")
    assert frame == "velodyne" and "'/os_sensor' differs from the frame_id parameter 'velodyne'" in warning
    scan = prepare(valid("base_link"), KITTI, use_labels=True, max_range=0.0, frame_override="velodyne")
    assert scan.frame_id == "velodyne" and "'base_link'" in scan.warning and len(scan.points) == 500


def test_a_huge_hostile_frame_id_is_cut_in_the_reason():
    with pytest.raises(Rejected) as info:
        prepare(valid("/" + "x" * 100_000), KITTI, use_labels=True, max_range=0.0)
    assert info.value.reason == "bad_frame" and len(str(info.value)) < 300


def test_log_throttle_is_per_message_and_bounded():
    throttle = LogThrottle(5.0, max_keys=2)
    assert throttle("a", now=0.0) and throttle("b", now=1.0)  # another message is not held back
    assert not throttle("a", now=4.9) and throttle("a", now=5.0)  # a repeat is, for 5 s
    assert throttle("c", now=6.5) and set(throttle._last) == {"a", "c"}  # full: the expired "b" is forgotten
