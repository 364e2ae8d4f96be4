"""`olsd replay BAG`: publish a bag's clouds, odometry and TF into a live ROS 2 graph at the recorded rate.

Plays the PointCloud2 topics (all, or the one named), the nav_msgs/Odometry topics (one may be renamed, e.g.
to the node's ~/odom), /tf and /tf_static (transient local, like a static broadcaster) in bag-time order,
paced by the bag's receive stamps divided by `rate`; `clock`
also publishes /clock (rosgraph_msgs/Clock, bag time) so nodes with use_sim_time follow the bag.
Messages go out exactly as recorded: the bag's CDR bytes are published raw (rclpy `publish(bytes)`),
with publishers of the rclpy message types. A topic whose type does not import is skipped and named
(the ROS 2 PyPI wheels lack tf2_msgs, so there /tf and /tf_static cannot be published: a full ROS 2
install has it).

Large clouds (a KITTI scan is ~2 MB) need the Fast DDS profile with a big shared-memory segment:
`export FASTRTPS_DEFAULT_PROFILES_FILE=<repo>/launch_configs/fastdds_large_data.xml`.
"""

from __future__ import annotations

import importlib
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from olsd_ros.data.bags import CLOUD_TYPE, TF_TYPE, bag_info
from olsd_ros.data.rosbag_messages import ODOM_TYPE
from olsd_ros.errors import DataFormatError, OlsdError

TF_TOPICS = ("/tf", "/tf_static")
CLOCK_TOPIC = "/clock"


@dataclass(frozen=True)
class ReplayOptions:
    """rate: bag seconds per wall second; topic: the one cloud topic to play (None: all PointCloud2 topics);
    clock_hz: /clock rate between messages; wait_subscribers: wait (up to wait_timeout_s) until every cloud
    topic has that many subscribers; delay_s: pause before playing (discovery); odom_to: publish the bag's
    odometry topic `odom_from` under this name (None: its own)."""

    rate: float = 1.0
    topic: str | None = None
    clock: bool = False
    loop: bool = False
    clock_hz: float = 20.0
    wait_subscribers: int = 0
    wait_timeout_s: float = 10.0
    delay_s: float = 0.0
    progress: bool = True
    odom_from: str = "/odom"
    odom_to: str | None = None


@dataclass
class ReplayStats:
    """Messages published per topic, topics skipped (topic: why), passes over the bag, Ctrl-C."""

    published: dict[str, int] = field(default_factory=dict)
    skipped: dict[str, str] = field(default_factory=dict)
    passes: int = 0
    interrupted: bool = False


def _msg_class(msgtype: str) -> Any:
    """The rclpy class of "pkg/msg/Name"; OlsdError naming the package when it does not import."""
    pkg, _, name = msgtype.split("/")
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), name)
    except (ImportError, AttributeError):
        raise OlsdError(f"{pkg} is not importable here (not among the installed ROS 2 message packages)") from None


def select_topics(info: dict[str, Any], topic: str | None) -> list[str]:
    """The bag topics to play: the cloud topic(s) and the TF topics present; DataFormatError naming the
    bag's topics when `topic` is missing or is not a PointCloud2."""
    topics = info["topics"]
    present = ", ".join(f"{t} ({v['type']})" for t, v in topics.items()) or "none"
    if topic is not None and topics.get(topic, {}).get("type") != CLOUD_TYPE:
        raise DataFormatError(f"{info['path']}: no PointCloud2 topic {topic!r}; the bag's topics are {present}")
    clouds = [topic] if topic else [t for t, v in topics.items() if v["type"] == CLOUD_TYPE]
    if not clouds:
        raise DataFormatError(f"{info['path']}: no PointCloud2 topic to play; the bag's topics are {present}")
    odometry = [t for t, v in topics.items() if v["type"] == ODOM_TYPE]
    return clouds + odometry + [t for t in TF_TOPICS if topics.get(t, {}).get("type") == TF_TYPE]


def _qos(topic: str, count: int) -> Any:
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    if topic == "/tf_static":
        return QoSProfile(depth=max(count, 1), reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
    return QoSProfile(depth=100 if topic == "/tf" else 10, reliability=ReliabilityPolicy.RELIABLE)


class Player:
    """Publishers for the selected topics on one node, and the paced playback loop."""

    def __init__(self, bag: Path, opts: ReplayOptions, context: Any) -> None:
        from rclpy.node import Node

        if opts.rate <= 0:
            raise OlsdError(f"--rate must be > 0, got {opts.rate}")
        self.bag, self.opts, self.info = bag, opts, bag_info(bag)
        self.stats = ReplayStats()
        self.node = Node(f"olsd_replay_{os.getpid()}", context=context)
        self.publishers: dict[str, Any] = {}
        for topic in select_topics(self.info, opts.topic):
            meta = self.info["topics"][topic]
            try:
                name = opts.odom_to if topic == opts.odom_from and opts.odom_to else topic
                self.publishers[topic] = self.node.create_publisher(_msg_class(meta["type"]), name,
                                                                    _qos(topic, meta["count"]))
            except OlsdError as exc:
                self.stats.skipped[topic] = f"{exc}; not published"
                self.node.get_logger().warning(f"{topic}: {self.stats.skipped[topic]}")
        self.clock = None
        if opts.clock:
            from rosgraph_msgs.msg import Clock

            self.clock = self.node.create_publisher(Clock, CLOCK_TOPIC, 10)

    def close(self) -> None:
        self.node.destroy_node()

    def wait_for_subscribers(self) -> None:
        """Until every cloud publisher has `wait_subscribers` subscribers; OlsdError after the timeout."""
        clouds = [p for t, p in self.publishers.items() if self.info["topics"][t]["type"] == CLOUD_TYPE]
        deadline = time.monotonic() + self.opts.wait_timeout_s
        while any(p.get_subscription_count() < self.opts.wait_subscribers for p in clouds):
            if time.monotonic() > deadline:
                raise OlsdError(f"no {self.opts.wait_subscribers} subscriber(s) on the cloud topics within "
                                f"{self.opts.wait_timeout_s} s")
            time.sleep(0.05)

    def _publish_clock(self, bag_ns: int) -> None:
        from rosgraph_msgs.msg import Clock

        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = bag_ns // 10**9, bag_ns % 10**9
        self.clock.publish(msg)

    def _wait_until(self, wall: float, bag_at: Callable[[float], int]) -> None:
        """Sleep until `wall` (monotonic s), publishing /clock (bag time `bag_at(now)`) at clock_hz meanwhile."""
        period = 1.0 / self.opts.clock_hz
        while (left := wall - time.monotonic()) > 0:
            time.sleep(min(left, period) if self.clock else left)
            if self.clock and time.monotonic() < wall:
                self._publish_clock(bag_at(time.monotonic()))

    def play_once(self) -> None:
        """One pass over the bag at the recorded rate (bag time from the bag's first stamp)."""
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
        from tqdm import tqdm

        rate = self.opts.rate
        with AnyReader([self.bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
            conns = [c for c in reader.connections if c.topic in self.publishers]
            total = sum(self.info["topics"][t]["count"] for t in self.publishers)
            t0_bag, t0_wall = reader.start_time, time.monotonic()

            def bag_at(wall: float) -> int:
                return t0_bag + int((wall - t0_wall) * rate * 1e9)

            with tqdm(total=total, desc=f"replay {self.bag.name}", unit="msg", disable=not self.opts.progress) as bar:
                for conn, stamp, raw in reader.messages(connections=conns):
                    self._wait_until(t0_wall + (stamp - t0_bag) / 1e9 / rate, bag_at)
                    if self.clock:
                        self._publish_clock(stamp)
                    self.publishers[conn.topic].publish(bytes(raw))
                    self.stats.published[conn.topic] = self.stats.published.get(conn.topic, 0) + 1
                    bar.update()
        self.stats.passes += 1

    def play(self) -> ReplayStats:
        """Play once (or until Ctrl-C with `loop`); Ctrl-C stops cleanly and is reported in the stats."""
        try:
            if self.opts.wait_subscribers:
                self.wait_for_subscribers()
            time.sleep(self.opts.delay_s)
            self.play_once()
            while self.opts.loop:
                self.play_once()
        except KeyboardInterrupt:
            self.stats.interrupted = True
        return self.stats


def replay(bag: str | os.PathLike, opts: ReplayOptions | None = None, context: Any = None) -> ReplayStats:
    """Publish `bag` into the ROS graph of `context` (None: a context of our own, on ROS_DOMAIN_ID)."""
    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    own = context is None
    if own:
        context = Context()
        rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    player = None
    try:
        player = Player(Path(bag), opts or ReplayOptions(), context)
        return player.play()
    finally:
        if player is not None:
            player.close()
        if own:
            rclpy.try_shutdown(context=context)
