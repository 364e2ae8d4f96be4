"""`ros2 run olsd_ros completion_node`: semantic scene completion of incoming LiDAR scans.

A thin rclpy layer over the core library, in the style of octomap_server / nvblox_ros:

- subscribes `cloud_in` (sensor-data QoS); the callback only queues the scan (newest kept, drops counted)
  and a worker thread runs the pipeline, so the executor never blocks;
- publishes `~/completed_map` (PointCloud2 x, y, z, label, rgb), `~/semantic_markers` (MarkerArray, only
  while subscribed, at most `marker_rate_hz`) and optionally `~/observed`, all latched; `/diagnostics` at 1 Hz;
- with `fuse` (default), merges each completion into a bounded sliding-window semantic map in `odom_frame`
  (olsd_ros.fusion; poses from TF or `~/odom`, see node/poses.py), published as `~/fused_map` (PointCloud2 x, y,
  z, label, rgb, confidence) and `~/fused_markers`, latched, at most `fused_rate_hz`; a scan without a pose, or
  one the pose gate refuses (time going backwards, a teleport: the map is reset) is counted in /diagnostics and
  warned about at most every 5 s per kind;
- `~/reset` (std_srvs/Empty) clears the outputs, the fused map, the queue and the counters.

Start-up validates every parameter and loads the models, failing fast (FATAL log, exit code 1). A bad cloud
(reasons in `scan_input.py`) or a pipeline error is logged (each distinct message at most every 5 s) and counted
in /diagnostics, never fatal. See `params.py` for the parameters.
"""

from __future__ import annotations

import sys
import threading
import time
import traceback
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import SetParametersResult
from rclpy.exceptions import InvalidParameterTypeException, ParameterException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header
from std_srvs.srv import Empty
from visualization_msgs.msg import MarkerArray

from olsd_ros.config import resolve_device
from olsd_ros.data.grid_cloud import grid_cloud, grouped_voxels, voxel_cloud
from olsd_ros.errors import OlsdError
from olsd_ros.fusion.mapper import Mapper
from olsd_ros.fusion.pose_gate import FUSE
from olsd_ros.fusion.voxel_map import FusionConfig
from olsd_ros.models_dir import (
    check_model_dir,
    default_model_dir,
)
from olsd_ros.node import messages
from olsd_ros.node.params import PARAMS, Settings, descriptor, validate
from olsd_ros.node.poses import OdomPoses, PoseSource, TfPoses, resolve_source
from olsd_ros.node.scan_input import Rejected, prepare
from olsd_ros.node.stats import LogThrottle, Snapshot, Stats
from olsd_ros.node.worker import LatestQueue, Worker
from olsd_ros.options import SamplingOptions
from olsd_ros.spec import SceneSpec, get_spec

NODE_NAME = "completion_node"
DIAGNOSTICS_PERIOD_S = 1.0
SUMMARY_PERIOD_S = 10.0
LOG_THROTTLE_S = 5.0
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class Completion(Protocol):
    grid: np.ndarray
    observed: np.ndarray
    timings_ms: dict[str, float]
    uncertainty: np.ndarray | None
    visibility: np.ndarray | None


class Pipeline(Protocol):
    """What the node needs of `olsd_ros.pipeline.CompletionPipeline` (tests inject a double)."""

    spec: SceneSpec

    def complete(self, points: np.ndarray, labels: np.ndarray | None = None, opts: SamplingOptions = ..., *,
                 max_range: float = 80.0, segment: bool = True, refine: bool = True) -> Completion: ...

    def conditioning(self, mode: str) -> str: ...


class PipelineFactory(Protocol):
    def __call__(self, model_dir: Path, device: str) -> Pipeline: ...


def load_pipeline(model_dir: Path, device: str) -> Pipeline:
    """The real pipeline from `model_dir`; OlsdError naming what is missing or wrong.

    Loaded on a short-lived thread: the first torch op of a thread creates its OpenMP team, and a team left on
    the main (executor) thread competes with the inference worker's, measured 1.3x slower per scan (1099 vs
    842 ms, shipped kitti models, 2 cores).
    """
    check_model_dir(model_dir)
    try:
        from olsd_ros.pipeline import CompletionPipeline
    except ImportError as exc:
        raise OlsdError(f"the completion pipeline (olsd_ros.pipeline) cannot be imported: {exc}") from None
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="olsd_load") as loader:
        return loader.submit(CompletionPipeline.from_pretrained, model_dir, device=device).result()


@dataclass(frozen=True)
class Job:
    """A queued scan: the message, when it arrived (monotonic s) and the reset generation it belongs to."""

    msg: PointCloud2
    received_s: float
    generation: int


@dataclass(frozen=True)
class Latest:
    """The newest completed grid and its header, kept for the rate-limited markers."""

    grid: np.ndarray
    header: Header
    generation: int


class CompletionNode(Node):
    """Subscribes clouds, completes them in a worker thread, publishes clouds, markers and diagnostics."""

    def __init__(self, pipeline_factory: PipelineFactory = load_pipeline, **node_kwargs: Any) -> None:
        super().__init__(NODE_NAME, **node_kwargs)
        try:
            self._setup(pipeline_factory)
        except BaseException:
            self.destroy_node()
            raise

    # ----------------------------------------------------------------------------------------- set-up
    def _setup(self, pipeline_factory: PipelineFactory) -> None:
        self.settings = self._declare_parameters()
        self.spec = get_spec(self.settings.scene)
        self.model_dir = Path(self.settings.model_dir or default_model_dir(self.spec.name))
        self.device = str(resolve_device(self.settings.device))  # ConfigError (an OlsdError) if no CUDA
        self.pipeline = pipeline_factory(self.model_dir, self.device)
        if self.pipeline.spec.name != self.spec.name:
            raise OlsdError(f"the models in {self.model_dir} are for scene {self.pipeline.spec.name!r}, "
                            f"but scene is {self.spec.name!r}")
        used = self.pipeline.conditioning(self.settings.conditioning)  # OlsdError if the models cannot do it
        self.stats = Stats()
        self.queue: LatestQueue[Job] = LatestQueue(self.settings.queue_size)
        self._lock = threading.Lock()  # guards generation, latest, last_frame and publishing order
        self._generation = 0
        self._latest: Latest | None = None
        self._last_frame = self.settings.frame_id
        self._last_marker_s = -np.inf
        self._summary_prev = Snapshot()
        self._log_throttle = LogThrottle(LOG_THROTTLE_S)
        self._completed_pub = self.create_publisher(PointCloud2, "~/completed_map", LATCHED)
        self._observed_pub = self.create_publisher(PointCloud2, "~/observed", LATCHED)
        self._marker_pub = self.create_publisher(MarkerArray, "~/semantic_markers", LATCHED)
        self._setup_fusion()
        self._diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self._cloud_sub = self.create_subscription(PointCloud2, "cloud_in", self._on_cloud, qos_profile_sensor_data)
        self.create_service(Empty, "~/reset", self._on_reset)
        self.create_timer(DIAGNOSTICS_PERIOD_S, self._publish_diagnostics)
        self.create_timer(SUMMARY_PERIOD_S, self._log_summary)
        self._worker = Worker(self.queue, self._process, self._idle)
        self._worker.start()
        self.get_logger().info(
            f"ready: scene {self.spec.name}, models {self.model_dir}, device {self.device}, conditioning {used}, "
            f"listening on {self._cloud_sub.topic_name}")

    def _setup_fusion(self) -> None:
        """The fused map, its pose source and publishers (nothing when `fuse` is off)."""
        self.mapper: Mapper | None = None
        self.poses: PoseSource | None = None
        self._fusion_throttle = LogThrottle(LOG_THROTTLE_S)
        self._fused_sent, self._last_fused_s = -1, -np.inf
        s = self.settings
        if not s.fuse:
            return
        size = round(s.fused_size_m / s.fused_voxel)
        config = FusionConfig(size=(size, size, round(s.fused_height_m / s.fused_voxel)), voxel=s.fused_voxel)
        self.mapper = Mapper(self.spec, config)
        source = resolve_source(s.pose_source)
        if source == "tf":
            try:
                self.poses = TfPoses(self, s.odom_frame)
            except ImportError:
                raise OlsdError("pose_source is tf but tf2_ros cannot be imported; install ros-jazzy-tf2-ros or "
                                "use pose_source:=odom with a nav_msgs/Odometry topic on ~/odom") from None
        else:
            self.poses = OdomPoses(self, s.odom_frame, s.sensor_offset, self._warn_fusion)
        self._fused_pub = self.create_publisher(PointCloud2, "~/fused_map", LATCHED)
        self._fused_marker_pub = self.create_publisher(MarkerArray, "~/fused_markers", LATCHED)
        self.get_logger().info(f"fusing into {s.odom_frame}: {size} x {size} x {config.size[2]} voxels of "
                               f"{s.fused_voxel} m ({config.nbytes / 2**20:.0f} MB), poses from {source}")

    def _declare_parameters(self) -> Settings:
        self.add_on_set_parameters_callback(self._check_parameters)
        for spec in PARAMS:
            try:
                self.declare_parameter(spec.name, spec.default, descriptor(spec))
            except ParameterException as exc:
                example = f" (a {type(spec.default).__name__}, e.g. {spec.name}:={spec.default!r})"
                hint = example if isinstance(exc, InvalidParameterTypeException) else ""
                reason = str(exc).removesuffix(f": {spec.name}")
                raise OlsdError(f"invalid parameter {spec.name}: {reason}{hint}") from None
        self.add_post_set_parameters_callback(self._parameters_set)
        return self._read_settings()

    def _read_settings(self) -> Settings:
        return Settings.from_values({p.name: self.get_parameter(p.name).value for p in PARAMS})

    def _check_parameters(self, params: list[Parameter]) -> SetParametersResult:
        for param in params:
            reason = validate(param.name, param.value)
            if not reason and param.name == "conditioning" and hasattr(self, "pipeline"):
                try:
                    self.pipeline.conditioning(param.value)
                except OlsdError as exc:
                    reason = str(exc)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _parameters_set(self, params: list[Parameter]) -> None:
        self.settings = self._read_settings()
        changes = ", ".join(f"{p.name}={p.value!r}" for p in params)
        self.get_logger().info(f"parameters changed: {changes} (effective from the next scan)")

    def close(self) -> None:
        """Stop the worker (waits for the scan in progress)."""
        if not self._worker.stop():
            self.get_logger().warning("the worker did not stop within 5 s; abandoning the scan in progress")

    # ----------------------------------------------------------------------------------------- input
    def _on_cloud(self, msg: PointCloud2) -> None:
        self.stats.received()
        if self.queue.put(Job(msg, time.monotonic(), self._generation)):
            self.get_logger().debug("inference busy: dropped the oldest queued scan")

    # ----------------------------------------------------------------------------------------- worker
    def _process(self, job: Job) -> None:
        settings, start = self.settings, time.perf_counter()
        try:
            scan = prepare(job.msg, self.spec, settings.use_labels, settings.max_range, settings.frame_id,
                           settings.min_range)
            read_ms = (time.perf_counter() - start) * 1e3
            if scan.warning:
                self._warn(scan.warning)
            opts = SamplingOptions(settings.structure_steps, settings.latent_steps, settings.mask_mode,
                                   seed=settings.seed, num_samples=settings.num_samples,
                                   conditioning=settings.conditioning, guidance=settings.guidance)
            completion = self.pipeline.complete(scan.points, scan.labels, opts, max_range=settings.max_range or np.inf,
                                                segment=settings.segment, refine=settings.refine)
            publish_start = time.perf_counter()
            header = Header(stamp=job.msg.header.stamp, frame_id=scan.frame_id)
            if not self._publish(completion, header, settings, job.generation):
                return  # reset while this scan was in flight: its result is discarded
            fuse_start = time.perf_counter()
            self._fuse(completion, header, job.generation)
            fuse_ms = (time.perf_counter() - fuse_start) * 1e3
        except Rejected as exc:
            self._reject(exc)
            return
        except Exception as exc:  # a pipeline or message failure: log and count it, keep serving
            self._fail(exc)
            return
        timings = {"read_cloud": read_ms, **completion.timings_ms,
                   "publish": (fuse_start - publish_start) * 1e3, **({"fuse": fuse_ms} if self.mapper else {}),
                   "end_to_end": (time.monotonic() - job.received_s) * 1e3}
        self.stats.completed(timings)
        self.get_logger().debug(
            f"scan {header.stamp.sec}.{header.stamp.nanosec:09d}: {len(scan.points)}/{scan.num_received} points "
            f"-> {int(np.count_nonzero(completion.grid))} voxels; "
            + ", ".join(f"{k} {v:.0f} ms" for k, v in timings.items()))
        self._publish_markers()
        self._publish_fused()

    def _fuse(self, completion: Completion, header: Header, generation: int) -> None:
        """Merge the completion into the fused map at the sensor's pose (counted and warned about if none)."""
        if self.mapper is None or self.poses is None:
            return
        stamp_ns = header.stamp.sec * 10**9 + header.stamp.nanosec
        pose, why = self.poses.lookup(stamp_ns, header.frame_id)
        with self._lock:
            if generation != self._generation:
                return
        confidence = None if completion.uncertainty is None else 1.0 - completion.uncertainty
        verdict = self.mapper.add(completion.grid, completion.visibility, stamp_ns, pose, confidence, why)
        if verdict.action != FUSE:
            self._warn_fusion(verdict.reason, key=verdict.action + verdict.reason.split(":")[0])

    def _warn_fusion(self, message: str, key: str | None = None) -> None:
        """A fusion problem, logged at most every 5 s per kind (`key`), however often it happens."""
        if self._fusion_throttle(key or message):
            self.get_logger().warning(f"fusion: {message}")

    def _publish_fused(self, force: bool = False) -> None:
        """~/fused_map (and its markers while subscribed) if the map changed and the rate allows."""
        if self.mapper is None or (not force and (
                self.mapper.version == self._fused_sent
                or time.monotonic() - self._last_fused_s < 1.0 / self.settings.fused_rate_hz)):
            return
        voxels, version = self.mapper.voxels()
        header = Header(stamp=self.get_clock().now().to_msg(), frame_id=self.settings.odom_frame)
        self._fused_pub.publish(messages.to_ros_cloud(
            voxel_cloud(voxels.xyz, voxels.labels, self.spec, voxels.confidence), header))
        if self.settings.publish_markers and self._fused_marker_pub.get_subscription_count() > 0:
            self._fused_marker_pub.publish(messages.class_markers(
                grouped_voxels(voxels.xyz, voxels.labels, self.spec), self.mapper.map.config.voxel, header))
        self._fused_sent, self._last_fused_s = version, time.monotonic()

    def _reject(self, exc: Rejected) -> None:
        self.stats.rejected(exc.reason, str(exc))
        message = f"cloud rejected ({exc.reason}): {exc}"
        if self._log_throttle(message):
            self.get_logger().warning(message)

    def _warn(self, message: str) -> None:
        self.stats.warned(message)
        if self._log_throttle(message):
            self.get_logger().warning(f"cloud accepted with a warning: {message}")

    def _fail(self, exc: Exception) -> None:
        if not self.context.ok():
            return  # shutting down (SIGINT): the scan in flight cannot be published any more
        message = f"{type(exc).__name__}: {exc}"
        self.stats.failed(message)
        if self._log_throttle(message):
            self.get_logger().error(f"completion failed: {message}")
        self.get_logger().debug(traceback.format_exc())

    def _publish(self, completion: Completion, header: Header, settings: Settings, generation: int) -> bool:
        """Publish the clouds of `completion` unless a reset happened since the scan arrived."""
        confidence = None if completion.uncertainty is None else 1.0 - completion.uncertainty
        cloud = messages.to_ros_cloud(grid_cloud(completion.grid, self.spec, confidence), header)
        observed = (messages.to_ros_cloud(grid_cloud(completion.observed, self.spec), header)
                    if settings.publish_observed else None)
        with self._lock:
            if generation != self._generation:
                return False
            self._completed_pub.publish(cloud)
            if observed is not None:
                self._observed_pub.publish(observed)
            self._latest = Latest(completion.grid, header, generation)
            self._last_frame = header.frame_id
        return True

    def _publish_markers(self) -> None:
        """Markers of the newest completion, if wanted, subscribed, not yet sent and the rate allows."""
        settings, latest = self.settings, self._latest
        if (latest is None or not settings.publish_markers or self._marker_pub.get_subscription_count() == 0
                or time.monotonic() - self._last_marker_s < 1.0 / settings.marker_rate_hz):
            return
        markers = messages.semantic_markers(latest.grid, self.spec, latest.header)
        with self._lock:
            if latest.generation == self._generation:
                self._marker_pub.publish(markers)
                self._last_marker_s = time.monotonic()
                if self._latest is latest:
                    self._latest = None

    def _idle(self) -> None:
        """No scan waiting: send markers and fused maps the rate limit held back or that a new subscriber wants."""
        try:
            self._publish_markers()
            self._publish_fused()
        except Exception as exc:  # never let the worker thread die
            self._fail(exc)

    # ----------------------------------------------------------------------------------------- services
    def _on_reset(self, request: Empty.Request, response: Empty.Response) -> Empty.Response:
        with self._lock:
            self._generation += 1
            self.queue.clear()
            self.stats.reset()
            self._latest = None
            self._summary_prev = Snapshot()
            header = Header(stamp=self.get_clock().now().to_msg(), frame_id=self.settings.frame_id or self._last_frame)
            empty = messages.to_ros_cloud(grid_cloud(np.zeros(self.spec.grid, np.uint8), self.spec), header)
            self._completed_pub.publish(empty)
            self._observed_pub.publish(empty)
            self._marker_pub.publish(MarkerArray(markers=[messages.delete_all(header)]))
            if self.mapper is not None:
                self.mapper.reset()
                self._publish_fused(force=True)
                self._fused_marker_pub.publish(MarkerArray(markers=[messages.delete_all(
                    Header(stamp=header.stamp, frame_id=self.settings.odom_frame))]))
        self.get_logger().info("reset: outputs and fused map cleared, queue and counters zeroed")
        return response

    # ----------------------------------------------------------------------------------------- reporting
    def _publish_diagnostics(self) -> None:
        info = {"scene": self.spec.name, "device": self.device, "model dir": str(self.model_dir),
                "input topic": self._cloud_sub.topic_name, **self._fusion_info()}
        self._diag_pub.publish(messages.diagnostic_array(
            self.stats.snapshot(self.queue.dropped), f"{self.get_name()}: semantic completion", self.device,
            info, self._cloud_sub.topic_name, self.get_clock().now().to_msg()))

    def _fusion_info(self) -> dict[str, str]:
        if self.mapper is None:
            return {"fusion": "off"}
        st = self.mapper.stats
        info = {"fused scans": str(st.fused), "fusion skipped (no pose)": str(st.no_pose),
                "fusion skipped (pose gate)": str(st.skipped), "fusion resets (pose gate)": str(st.resets),
                "last fusion issue": st.last_issue}
        if st.ms:
            info["fusion median ms"] = f"{np.median(st.ms):.1f}"
        if isinstance(self.poses, OdomPoses):
            info["odometry messages ignored"] = str(self.poses.rejected)
        return info

    def _log_summary(self) -> None:
        snap, prev = self.stats.snapshot(self.queue.dropped), self._summary_prev
        self._summary_prev = snap
        if snap.received == prev.received:
            self.get_logger().info(f"no clouds on {self._cloud_sub.topic_name} in the last {SUMMARY_PERIOD_S:.0f} s")
            return
        total = snap.latency.get("total")
        self.get_logger().info(
            f"last {SUMMARY_PERIOD_S:.0f} s: {snap.received - prev.received} clouds, "
            f"{snap.processed - prev.processed} completed, {max(0, snap.dropped - prev.dropped)} dropped, "
            f"{snap.rejected_total - prev.rejected_total} rejected, {snap.errors - prev.errors} failed"
            + (f"; total latency median {total.median_ms:.0f} ms" if total else ""))


def main(args: list[str] | None = None) -> int:
    """Console entry: run the node until SIGINT; 1 if start-up fails (models missing, bad parameters)."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    from olsd_ros.node.memory import pin_mmap_threshold

    pin_mmap_threshold()  # before the first scan-sized buffer: a flat resident set over long runs
    rclpy.init(args=args)
    try:
        node = CompletionNode(load_pipeline)
    except OlsdError as exc:
        rclpy.logging.get_logger(NODE_NAME).fatal(str(exc))
        rclpy.try_shutdown()
        return 1
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.close()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
