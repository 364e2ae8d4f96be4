"""`olsd soak`: N real scans replayed at R Hz over DDS into `completion_node`, started as its own process; prints the
node's RSS over time, its growth after warm-up, end-to-end latency percentiles and drops.

    olsd soak --count 1000 --rate 10 --out soak.json                  # the shipped models/kitti
    olsd soak --model DIR --seq SEQ --count 1000 --rate 10            # other models, another sequence

Scans are a SemanticKITTI sequence (default: the real sample in test/data of a source checkout; looped), published
best effort as a driver would, each with its own stamp and, on the node's ~/odom, a pose driving 1 m further along x
per scan (so the node's fused map slides its window over a kilometre in 1,000 scans); an answer is the
~/completed_map with that stamp. A scan the
node is still busy with when the next arrives is dropped by its queue (counted in /diagnostics as "queue drops"): at
10 Hz most scans are dropped when a completion takes longer than 100 ms. Ctrl-C stops the replay and still reports
what was measured.
The node runs in its own session (Ctrl-C reaches only this process) and is stopped with SIGINT at the end.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data import semantickitti as sk
from olsd_ros.errors import OlsdError
from olsd_ros.models_dir import default_model_dir
from olsd_ros.node.process import large_data_profile, node_command, node_process

SEQ = Path(__file__).resolve().parents[2] / "test" / "data" / "semantickitti_mini" / "sequences" / "00"
DOMAIN_ID = 232  # the tests use 1..231; Fast DDS default ports allow at most 232
CLOUD_TOPIC = "/velodyne_points"
ANSWER_TOPIC = "/completion_node/completed_map"
DIAG_NAME = "completion_node: semantic completion"
NODE_COUNTERS = ("scans received", "scans processed", "queue drops", "rejected", "pipeline errors",
                 "total median ms", "end_to_end median ms", "fused scans", "fusion skipped (no pose)",
                 "fusion skipped (pose gate)", "fusion median ms")
ODOM_TOPIC = "/completion_node/odom"


@dataclass
class Config:
    """One soak run: the models, how many scans at what rate, and how it is measured."""

    model_dir: Path
    count: int = 1000
    rate_hz: float = 10.0
    steps: int = 10
    warmup: int = 100
    sample_s: float = 5.0
    drain_s: float = 15.0
    domain: int = DOMAIN_ID
    seq: Path = SEQ
    log: Path = Path("soak_node.log")
    progress: bool = True
    node_env: dict[str, str] = field(default_factory=dict)


@dataclass
class Sample:
    """The node's resident memory over one sampling window ending `t_s` s into the replay, after `sent` scans:
    the lowest and highest RSS read at each publish (a completion in flight lifts RSS for a moment; the floor
    is what a leak raises)."""

    t_s: float
    sent: int
    answered: int
    rss_min_mb: float
    rss_max_mb: float


class Window:
    """RSS reads of the node since the last sample."""

    def __init__(self) -> None:
        self.reads: list[float] = []

    def read(self, pid: int) -> None:
        self.reads.append(rss_mb(pid))

    def sample(self, t_s: float, sent: int, answered: int) -> Sample:
        reads, self.reads = self.reads, []
        return Sample(t_s, sent, answered, min(reads), max(reads))


@dataclass
class Measured:
    samples: list[Sample] = field(default_factory=list)
    latencies_ms: list[float] = field(default_factory=list)
    sent: int = 0
    node: dict[str, str] = field(default_factory=dict)
    last_answered: bool = False
    interrupted: bool = False
    node_exit: int | None = None


def rss_mb(pid: int) -> float:
    """Resident set size of process `pid` in MB (VmRSS of /proc/PID/status; psutil is not needed)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError(f"no VmRSS for process {pid}")


def load_scans(seq: Path) -> list[pc2.PointCloud]:
    """The sequence's scans with their point labels as PointClouds (x, y, z, intensity, label)."""
    clouds = []
    for path in sorted((seq / "velodyne").glob("*.bin")):
        scan = sk.read_scan(path)
        clouds.append(pc2.pack_columns(pc2.kitti_columns(scan, sk.read_point_labels(
            seq / "labels" / f"{path.stem}.label", len(scan)))))
    if not clouds:
        raise SystemExit(f"no scans in {seq / 'velodyne'}")
    return clouds


class Replayer:
    """A client node in its own rclpy context: publishes stamped scans, times the answers, reads /diagnostics."""

    def __init__(self, domain: int) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Odometry
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import qos_profile_sensor_data
        from rclpy.signals import SignalHandlerOptions
        from sensor_msgs.msg import PointCloud2

        from olsd_ros.node.completion_node import LATCHED

        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node("olsd_soak", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.publisher = self.node.create_publisher(PointCloud2, CLOUD_TOPIC, qos_profile_sensor_data)
        self.odometry = self.node.create_publisher(Odometry, ODOM_TOPIC, 50)
        self.node.create_subscription(PointCloud2, ANSWER_TOPIC, self._on_answer, LATCHED)
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 10)
        self.sent_at: dict[int, float] = {}
        self.latencies_ms: list[float] = []
        self.diagnostics: dict[str, str] = {}
        self.diagnostics_count = 0

    def _on_answer(self, msg: Any) -> None:
        sent = self.sent_at.pop(msg.header.stamp.sec, None)
        if sent is not None:
            self.latencies_ms.append((time.monotonic() - sent) * 1e3)

    def _on_diagnostics(self, msg: Any) -> None:
        for status in msg.status:
            if status.name == DIAG_NAME:
                self.diagnostics = {kv.key: kv.value for kv in status.values}
                self.diagnostics_count += 1

    def spin_until(self, deadline: float, proc: subprocess.Popen, done: Any = lambda: False) -> None:
        while time.monotonic() < deadline and not done():
            if proc.poll() is not None:
                raise RuntimeError(f"the node exited with {proc.returncode} (see its log)")
            self.executor.spin_once(timeout_sec=min(0.01, max(0.0, deadline - time.monotonic())))

    def publish(self, msg: Any, index: int) -> None:
        """Publish `msg` stamped index + 1 s (stamps identify the answers), after its pose: x = index m."""
        from olsd_ros.node.poses import odometry_message

        pose = np.eye(4)
        pose[0, 3] = float(index)
        self.odometry.publish(odometry_message((index + 1) * 10**9, pose))
        msg.header.stamp.sec, msg.header.stamp.nanosec = index + 1, 0
        self.sent_at[index + 1] = time.monotonic()
        self.publisher.publish(msg)

    def close(self) -> None:
        self.node.destroy_node()
        self.context.try_shutdown()


def ros_messages(clouds: list[pc2.PointCloud]) -> list[Any]:
    from std_msgs.msg import Header

    from olsd_ros.node.messages import to_ros_cloud

    return [to_ros_cloud(cloud, Header(frame_id="velodyne")) for cloud in clouds]


def replay(cfg: Config, proc: subprocess.Popen, rep: Replayer, measured: Measured) -> None:
    """Publish cfg.count scans at cfg.rate_hz, sampling the node's RSS every cfg.sample_s s."""
    from tqdm import tqdm

    msgs = ros_messages(load_scans(cfg.seq))
    rep.spin_until(time.monotonic() + 120, proc, lambda: rep.publisher.get_subscription_count() > 0)
    if rep.publisher.get_subscription_count() == 0:
        raise RuntimeError("the node never subscribed")
    start, window = time.monotonic(), Window()
    next_sample = start
    bar = tqdm(total=cfg.count, unit="scan", disable=not cfg.progress, dynamic_ncols=True)
    try:
        for i in range(cfg.count):
            rep.spin_until(start + i / cfg.rate_hz, proc)
            rep.publish(msgs[i % len(msgs)], i)
            measured.sent = i + 1
            window.read(proc.pid)
            bar.update(1)
            if time.monotonic() >= next_sample:
                measured.samples.append(window.sample(time.monotonic() - start, i + 1, len(rep.latencies_ms)))
                next_sample += cfg.sample_s
                bar.set_postfix(answered=len(rep.latencies_ms), rss_mb=f"{measured.samples[-1].rss_min_mb:.0f}")
        rep.spin_until(time.monotonic() + cfg.drain_s, proc, lambda: cfg.count not in rep.sent_at)
        measured.last_answered = cfg.count not in rep.sent_at  # the queue never drops the last scan
    finally:
        bar.close()
        if proc.poll() is None:
            window.read(proc.pid)
            measured.samples.append(window.sample(time.monotonic() - start, measured.sent, len(rep.latencies_ms)))


def final_diagnostics(rep: Replayer, proc: subprocess.Popen) -> dict[str, str]:
    """The node's counters from a /diagnostics message published after the replay (1 Hz)."""
    seen = rep.diagnostics_count
    rep.spin_until(time.monotonic() + 3.0, proc, lambda: rep.diagnostics_count >= seen + 2)
    return {k: rep.diagnostics[k] for k in NODE_COUNTERS if k in rep.diagnostics}


def run(cfg: Config) -> Measured:
    """Start the node, replay, stop it; what was measured (also after Ctrl-C). The caller sets the Fast DDS
    profile for this process (`main` does)."""
    measured = Measured()
    params = {"structure_steps": cfg.steps, "latent_steps": cfg.steps}
    with node_process(node_command(cfg.model_dir, CLOUD_TOPIC, params), cfg.domain, cfg.log, cfg.node_env) as proc:
        rep = Replayer(cfg.domain)
        try:
            replay(cfg, proc, rep, measured)
        except KeyboardInterrupt:
            measured.interrupted = True
        finally:
            measured.latencies_ms = list(rep.latencies_ms)
            if proc.poll() is None:
                measured.node = final_diagnostics(rep, proc)
            rep.close()
    measured.node_exit = proc.returncode
    return measured


def summary(measured: Measured, warmup: int) -> dict[str, Any]:
    """RSS floor growth after warm-up (MB, from the first sample window after `warmup` scans to the last, and a
    least-squares slope MB per 100 scans), latency percentiles, drops."""
    after = [s for s in measured.samples if s.sent >= warmup] or measured.samples[-1:]
    growth = after[-1].rss_min_mb - after[0].rss_min_mb if after else math.nan
    sent = np.array([s.sent for s in after], float)
    slope = (float(np.polyfit(sent, [s.rss_min_mb for s in after], 1)[0]) * 100
             if len(after) >= 2 and np.ptp(sent) > 0 else math.nan)
    p50, p90, p99 = (np.percentile(measured.latencies_ms, [50, 90, 99]).tolist() if measured.latencies_ms
                     else [math.nan] * 3)
    return {"sent": measured.sent, "answered": len(measured.latencies_ms),
            "drops": measured.sent - len(measured.latencies_ms),
            "rss_start_mb": measured.samples[0].rss_min_mb if measured.samples else math.nan,
            "rss_after_warmup_mb": after[0].rss_min_mb if after else math.nan,
            "rss_end_mb": after[-1].rss_min_mb if after else math.nan,
            "rss_peak_mb": max((s.rss_max_mb for s in measured.samples), default=math.nan),
            "rss_growth_mb": growth, "rss_slope_mb_per_100_scans": slope,
            "latency_ms": {"p50": p50, "p90": p90, "p99": p99}, "last_answered": measured.last_answered,
            "node": measured.node,
            "interrupted": measured.interrupted, "node_exit": measured.node_exit}


def print_report(measured: Measured, stats: dict[str, Any], warmup: int) -> None:
    print(f"\n{'t s':>7} {'sent':>6} {'answered':>9} {'RSS min MB':>11} {'RSS max MB':>11}")
    for s in measured.samples:
        print(f"{s.t_s:7.1f} {s.sent:6d} {s.answered:9d} {s.rss_min_mb:11.1f} {s.rss_max_mb:11.1f}")
    lat = stats["latency_ms"]
    print(f"RSS floor {stats['rss_start_mb']:.1f} MB at start, {stats['rss_after_warmup_mb']:.1f} MB after {warmup} "
          f"scans, {stats['rss_end_mb']:.1f} MB at the end (peak {stats['rss_peak_mb']:.1f} MB): growth "
          f"{stats['rss_growth_mb']:+.1f} MB, slope {stats['rss_slope_mb_per_100_scans']:+.2f} MB per 100 scans")
    print(f"latency (publish -> completed_map) p50 {lat['p50']:.0f} ms, p90 {lat['p90']:.0f} ms, "
          f"p99 {lat['p99']:.0f} ms over {stats['answered']} answered scans")
    print(f"drops: {stats['drops']} of {stats['sent']} sent unanswered; node: "
          + ", ".join(f"{k} {v}" for k, v in stats["node"].items()))
    if stats["interrupted"]:
        print("interrupted (Ctrl-C): the figures cover the scans sent so far")
    print(f"node exit code {stats['node_exit']}")


def main(args: argparse.Namespace) -> int:
    """`olsd soak`: 0 when the node exited 0 at the end."""
    signal.signal(signal.SIGINT, signal.default_int_handler)  # Ctrl-C works even if the parent ignored SIGINT
    os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(large_data_profile())  # large scans: SHM segments of 32 MB
    seq, domain = args.seq or SEQ, args.domain if args.domain is not None else DOMAIN_ID
    if not seq.is_dir():
        raise OlsdError(f"--seq {seq}: no such sequence folder; pass a SemanticKITTI sequence (velodyne/*.bin)")
    model_dir = args.model or default_model_dir("kitti")
    node_env = {"MALLOC_MMAP_THRESHOLD_": str(args.mmap_threshold)} if args.mmap_threshold else {}
    cfg = Config(model_dir, args.count, args.rate, args.steps, args.warmup, args.sample, domain=domain,
                 seq=seq, log=args.log, progress=not args.no_progress, node_env=node_env)
    measured = run(cfg)
    stats = summary(measured, cfg.warmup)
    print_report(measured, stats, cfg.warmup)
    if args.out:
        report = {"config": {k: str(v) for k, v in asdict(cfg).items()}, **stats,
                  "samples": [asdict(s) for s in measured.samples]}
        args.out.write_text(json.dumps(report, indent=2))
        print(f"report written to {args.out}")
    return 0 if measured.node_exit == 0 else 1
