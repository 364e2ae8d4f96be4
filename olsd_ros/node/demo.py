"""`olsd demo` (`make demo`): online semantic scene completion end to end, the node as its own process over DDS.

1 synthesize a short KITTI-like sequence with ground truth -> 2 write it as a ROS 2 bag (mcap; x, y, z,
intensity as a LiDAR driver gives, no label field unless --with-labels) -> 3 start `completion_node` as a
separate process -> 4 replay the bag's scans into it, one at a
time with the sequence's pose as nav_msgs/Odometry on the node's ~/odom (publish, re-send until the node has
it, wait for its ~/completed_map) -> 5 record the answers in a results bag (mcap) and score every answered
frame with ground truth (official SSC metric: IoU, mIoU) -> 6 bird's-eye pictures (input | prediction | truth)
and the node's fusion counters (its ~/fused_map in odom) -> stop the node with SIGINT and check it exits 0.

The models are the shipped models/kitti unless `--model DIR`. Large clouds need the Fast DDS profile
launch_configs/fastdds_large_data.xml: the demo sets it for itself and the node (node/process.py; without it,
most 2 MB scans are lost).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data import rosbag_messages
from olsd_ros.data.bags import CloudFrame, read_clouds, write_kitti_bag
from olsd_ros.data.sequence import SequenceReader
from olsd_ros.errors import OlsdError
from olsd_ros.eval import results
from olsd_ros.eval.harness import scored_grid
from olsd_ros.eval.metrics import SSCConfusion
from olsd_ros.eval.sources import Truth, label_truth
from olsd_ros.models_dir import check_model_dir, default_model_dir
from olsd_ros.node.process import large_data_profile, node_command, node_process
from olsd_ros.spec import KITTI
from olsd_ros.synth.writer import SynthOptions, synthesize
from olsd_ros.viz.bev import grid_bev, save_panels, scan_bev

DOMAIN_ID = 150 + os.getpid() % 80
CLOUD_TOPIC = "/velodyne_points"
ODOM_TOPIC = "/completion_node/odom"
RESEND_S = 3.0
"""Re-send a scan after this long while the node's /diagnostics show it has not received it."""


@dataclass
class Answer:
    """One replayed scan: how often it was sent, the publish -> completed_map latency, the answer's CDR bytes."""

    sends: int
    latency_ms: float | None = None
    cloud: bytes | None = None


def model_dir_of(arg: Path | None) -> Path:
    """The model dir to use; exits with a clear message when it lacks a stage."""
    path = (arg or default_model_dir("kitti")).resolve()
    try:
        return check_model_dir(path)
    except OlsdError as exc:
        hint = "" if arg else " (the shipped default models/kitti is incomplete; pass --model DIR)"
        sys.exit(f"demo: {exc}{hint}")


def make_data(out: Path, frames: int, gt_every: int, seed: int, with_labels: bool) -> tuple[Path, Path]:
    """Synthesize the sequence and write it as an mcap bag (point labels only `with_labels`); returns
    (sequence, bag)."""
    print(f"1/6 synthesizing {frames} KITTI-like frames (seed {seed}, ground truth every {gt_every}) ...", flush=True)
    (seq,) = synthesize(out / "synth", seed, 1, SynthOptions("kitti", frames, gt_every), progress=False)
    print("2/6 writing the ROS 2 bag (mcap) ...", flush=True)
    return seq, write_kitti_bag(seq, out / "bag", storage="mcap", with_labels=with_labels, progress=False)


def node_params(args: argparse.Namespace) -> dict[str, Any]:
    return {"structure_steps": args.steps, "latent_steps": args.steps, "use_labels": args.with_labels}


class Feeder:
    """The demo's side of the graph: publishes scans, receives the node's outputs and its /diagnostics."""

    def __init__(self, node_proc: subprocess.Popen) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Odometry
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import qos_profile_sensor_data
        from sensor_msgs.msg import PointCloud2
        from visualization_msgs.msg import MarkerArray

        from olsd_ros.node.completion_node import LATCHED

        self.proc = node_proc
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=DOMAIN_ID)
        self.node = rclpy.create_node("olsd_demo_feeder", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.publisher = self.node.create_publisher(PointCloud2, CLOUD_TOPIC, qos_profile_sensor_data)
        self.odometry = self.node.create_publisher(Odometry, ODOM_TOPIC, 50)
        self.answers: dict[tuple[int, int], tuple[float, bytes]] = {}
        self.markers: list[tuple[int, bytes]] = []
        self.diagnostics: dict[str, str] = {}
        self.node.create_subscription(PointCloud2, results.MAP_TOPIC, self._on_map, LATCHED, raw=True)
        self.node.create_subscription(MarkerArray, results.MARKERS_TOPIC, self._on_markers, LATCHED, raw=True)
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 10)

    def _on_map(self, data: bytes) -> None:
        from rclpy.serialization import deserialize_message
        from sensor_msgs.msg import PointCloud2

        stamp = deserialize_message(data, PointCloud2).header.stamp
        self.answers[(stamp.sec, stamp.nanosec)] = (time.monotonic(), data)

    def _on_markers(self, data: bytes) -> None:
        from rclpy.serialization import deserialize_message
        from visualization_msgs.msg import MarkerArray

        markers = deserialize_message(data, MarkerArray).markers
        if markers:
            stamp = markers[0].header.stamp
            self.markers.append((stamp.sec * 10**9 + stamp.nanosec, data))

    def _on_diagnostics(self, msg: Any) -> None:
        for status in msg.status:
            if status.name.startswith("completion_node"):
                self.diagnostics = {kv.key: kv.value for kv in status.values}

    def received(self) -> int:
        """Scans the node reports received (its /diagnostics, 1 Hz); -1 before the first report."""
        return int(self.diagnostics.get("scans received", -1))

    def spin_until(self, done: Callable[[], bool], timeout: float) -> bool:
        """Spin until `done()` or `timeout` s; raises if the node process has exited."""
        deadline = time.monotonic() + timeout
        while not done():
            if self.proc.poll() is not None:
                raise OlsdError(f"completion_node exited with code {self.proc.returncode} (see its log)")
            if time.monotonic() > deadline:
                return False
            self.executor.spin_once(timeout_sec=0.05)
        return True

    def wait_for_node(self, timeout: float) -> None:
        """Until the node has subscribed to the scans and reported on /diagnostics (models loaded)."""
        up = self.spin_until(lambda: self.received() >= 0 and self.publisher.get_subscription_count() > 0, timeout)
        if not up:
            raise OlsdError(f"completion_node did not come up within {timeout:.0f} s (see its log)")

    def send_pose(self, stamp_ns: int, pose: np.ndarray) -> None:
        """The sensor's pose at a scan's stamp, as the odometry of the velodyne frame in odom."""
        from olsd_ros.node.poses import odometry_message

        self.odometry.publish(odometry_message(stamp_ns, pose))

    def complete(self, cloud: CloudFrame, timeout: float, pose: np.ndarray) -> Answer:
        """Publish one scan (re-sent until the node has received it), its pose before it, and wait up to
        `timeout` s for its answer."""
        from std_msgs.msg import Header

        from olsd_ros.node.messages import to_ros_cloud

        self.send_pose(cloud.stamp_ns, pose)
        key = divmod(cloud.stamp_ns, 10**9)
        header = Header(frame_id=cloud.frame_id)
        header.stamp.sec, header.stamp.nanosec = key
        msg = to_ros_cloud(pc2.pack_columns(pc2.kitti_columns(np.column_stack([cloud.xyz, cloud.intensity]),
                                                              cloud.labels)), header)
        answer, before, deadline = Answer(0), self.received(), time.monotonic() + timeout
        sent = time.monotonic()
        while time.monotonic() < deadline and key not in self.answers:
            self.publisher.publish(msg)
            answer.sends, sent = answer.sends + 1, time.monotonic()
            self.spin_until(lambda: key in self.answers or self.received() > before,
                            min(RESEND_S, deadline - time.monotonic()))
            if self.received() > before:
                self.spin_until(lambda: key in self.answers, deadline - time.monotonic())
        if key in self.answers:
            at, answer.cloud = self.answers[key]
            answer.latency_ms = (at - sent) * 1e3
        return answer

    def close(self) -> None:
        self.node.destroy_node()
        self.context.try_shutdown()


def grid_of(data: bytes) -> np.ndarray:
    """The learning-id grid [X, Y, Z] of a completed_map cloud (CDR bytes): its voxel centres, back to indices."""
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import PointCloud2

    points = pc2.read_points(deserialize_message(data, PointCloud2))
    index = np.floor((points.xyz - KITTI.lower) / KITTI.voxel_size).astype(np.int64)
    inside = ((index >= 0) & (index < KITTI.grid)).all(axis=1)
    grid = np.zeros(KITTI.grid, np.uint8)
    grid[tuple(index[inside].T)] = points.label[inside]
    return grid


def score(grid: np.ndarray, truth: Truth) -> SSCConfusion:
    confusion = SSCConfusion(KITTI.num_classes)
    confusion.add(scored_grid(grid, semantic=True), truth.target, truth.invalid)
    return confusion


def write_results_bag(out: Path, clouds: list[tuple[int, bytes]], markers: list[tuple[int, bytes]]) -> Path:
    """out/results (mcap): the node's completed_map and semantic_markers, at their header stamps."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    path = out / "results"
    with Writer(path, version=Writer.VERSION_LATEST, storage_plugin=StoragePlugin.MCAP) as writer:
        for (topic, msgtype), messages in zip(results.TOPICS, (clouds, markers), strict=True):
            conn = writer.add_connection(topic, msgtype, typestore=rosbag_messages.typestore(),
                                         offered_qos_profiles=[rosbag_messages.qos(transient_local=True)])
            for stamp_ns, data in messages:
                writer.write(conn, stamp_ns, data)
    return path


def save_picture(path: Path, cloud: CloudFrame, grid: np.ndarray, truth: Truth | None) -> None:
    tax = KITTI.taxonomy
    labels = tax.to_learning(cloud.labels) if cloud.labels is not None else None
    panels = [("input scan", scan_bev(cloud.xyz, KITTI, tax, labels)), ("completion", grid_bev(grid, tax))]
    legend = np.unique(grid)
    if truth is not None:
        panels.append(("ground truth", grid_bev(truth.target, tax, truth.invalid)))
        legend = np.union1d(legend, np.unique(truth.target))
    save_panels(path, panels, tax, KITTI, legend)


def fmt(value: float | None) -> str:
    return "   -" if value is None else f"{100 * value:5.1f}"


def replay(feeder: Feeder, clouds: list[CloudFrame], reader: SequenceReader, out: Path,
           timeout: float) -> tuple[list[dict[str, Any]], SSCConfusion, list[tuple[int, bytes]]]:
    """Feed every scan, score and draw each answer; per-frame records, the overall confusion, the answers."""
    total, answered, rows = SSCConfusion(KITTI.num_classes), [], []
    for i, cloud in enumerate(clouds):
        answer = feeder.complete(cloud, timeout, reader.poses[i])
        truth = label_truth(reader, i, KITTI)
        row = {"frame": i, "sends": answer.sends, "latency_ms": answer.latency_ms, "iou": None, "miou": None}
        if answer.cloud is not None:
            answered.append((cloud.stamp_ns, answer.cloud))
            grid = grid_of(answer.cloud)
            if truth is not None:
                confusion = score(grid, truth)
                total.matrix += confusion.matrix
                scores = confusion.scores()
                row.update(iou=scores["iou_completion"], miou=scores["miou"])
                save_picture(out / "pictures" / f"{i:06d}.png", cloud, grid, truth)
            row["voxels"] = int(np.count_nonzero(grid))
        rows.append(row)
        latency = "no answer" if answer.latency_ms is None else f"{answer.latency_ms:7.0f} ms"
        print(f"    scan {i:02d}: sent {answer.sends}x, answer {latency}, IoU {fmt(row['iou'])}, "
              f"mIoU {fmt(row['miou'])}" + ("" if truth is not None else " (no ground truth)"), flush=True)
    return rows, total, answered


def summarize(rows: list[dict[str, Any]], total: SSCConfusion, diagnostics: dict[str, str],
              with_labels: bool) -> dict[str, Any]:
    """Print and return the overall figures."""
    latencies = [r["latency_ms"] for r in rows if r["latency_ms"] is not None]
    scored = any(r["iou"] is not None for r in rows)
    overall = total.scores() if scored else {}
    summary = {"scans": len(rows), "answered": len(latencies), "unanswered": len(rows) - len(latencies),
               "median_latency_ms": float(np.median(latencies)) if latencies else None,
               "node_queue_drops": int(diagnostics.get("queue drops", 0)),
               "node_errors": int(diagnostics.get("pipeline errors", 0)),
               "iou": overall.get("iou_completion"), "miou": overall.get("miou"), "with_labels": with_labels,
               "fused_scans": int(diagnostics.get("fused scans", 0)),
               "fusion_skipped": int(diagnostics.get("fusion skipped (no pose)", 0))
               + int(diagnostics.get("fusion skipped (pose gate)", 0)),
               "fusion_median_ms": diagnostics.get("fusion median ms"), "frames": rows}
    median = "-" if summary["median_latency_ms"] is None else f"{summary['median_latency_ms']:.0f} ms"
    print(f"    answered {summary['answered']}/{summary['scans']}, median latency {median}, node queue drops "
          f"{summary['node_queue_drops']}, pipeline errors {summary['node_errors']}")
    source = "oracle: the dataset's point labels fed in" if summary.get("with_labels") else "geometry only"
    print(f"    overall (frames with ground truth; {source}): IoU {fmt(summary['iou'])}, mIoU {fmt(summary['miou'])}")
    print(f"    fused into ~/fused_map (odom): {summary['fused_scans']} scans, {summary['fusion_skipped']} skipped, "
          f"fusion median {summary['fusion_median_ms']} ms")
    return summary


def run(args: argparse.Namespace, model: Path) -> int:
    """The demo; 0 when every scan was answered and the node exited 0 on SIGINT."""
    out = args.out.resolve()
    seq, bag = make_data(out, args.frames, args.gt_every, args.seed, args.with_labels)
    clouds, reader = list(read_clouds(bag)), SequenceReader(seq, KITTI.grid)
    log = out / "node.log"
    print(f"3/6 starting completion_node (ROS_DOMAIN_ID {DOMAIN_ID}, models {model}, log {log}) ...", flush=True)
    with node_process(node_command(model, CLOUD_TOPIC, node_params(args)), DOMAIN_ID, log) as proc:
        feeder = Feeder(proc)
        try:
            feeder.wait_for_node(args.startup_timeout)
            print(f"4/6 replaying {len(clouds)} scans over DDS, one at a time ...", flush=True)
            rows, total, answered = replay(feeder, clouds, reader, out, args.timeout)
            feeder.spin_until(lambda: False, 1.5)  # the last markers and diagnostics
            print("5/6 writing the results bag ...", flush=True)
            results_bag = write_results_bag(out, answered, feeder.markers)
            print("6/6 summary")
            summary = summarize(rows, total, feeder.diagnostics, args.with_labels)
        finally:
            feeder.close()
    code = proc.returncode
    summary["node_exit_code"] = code
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    print(f"    completion_node stopped with SIGINT: exit code {code}")
    print(f"\noutputs:\n  sequence  {seq}\n  input bag {bag}\n  results   {results_bag} (mcap: completed_map, "
          f"semantic_markers)\n  pictures  {out / 'pictures'}/*.png\n  summary   {out / 'summary.json'}\n"
          f"  node log  {out / 'node.log'}")
    return 0 if code == 0 and summary["unanswered"] == 0 else 1


def main(args: argparse.Namespace) -> int:
    """`olsd demo`: 0 when every scan was answered and the node exited 0 on SIGINT."""
    os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(large_data_profile())  # before our first DDS participant
    model = model_dir_of(args.model)
    if args.out.exists():
        shutil.rmtree(args.out)
    args.out.mkdir(parents=True)
    start = time.monotonic()
    try:
        code = run(args, model)
    except OlsdError as exc:
        print(f"demo failed: {exc}", file=sys.stderr)
        return 1
    print(f"done in {time.monotonic() - start:.0f} s")
    return code
