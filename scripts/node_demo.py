"""Feed a running completion_node with a SemanticKITTI sequence and report its answers (no `ros2` CLI needed).

    export FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/launch_configs/fastdds_large_data.xml
    completion_node --ros-args -r cloud_in:=/velodyne_points &
    python scripts/node_demo.py /work/shared/data/semantickitti_mini/sequences/00 --rate 1 --count 5

Publishes the scans (with their labels if `--labels`) on `--topic`, best effort, as a driver would, and prints
for each `~/completed_map` received: voxel count and the time from publishing to the answer.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import rclpy
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data import semantickitti as sk
from olsd_ros.node.completion_node import LATCHED
from olsd_ros.node.messages import to_ros_cloud


def load_clouds(seq: Path, labels: bool) -> list[pc2.PointCloud]:
    """The sequence's scans as PointClouds (x, y, z, intensity [, label])."""
    clouds = []
    for path in sorted((seq / "velodyne").glob("*.bin")):
        scan = sk.read_scan(path)
        raw = sk.read_point_labels(seq / "labels" / f"{path.stem}.label", len(scan)) if labels else None
        clouds.append(pc2.pack_columns(pc2.kitti_columns(scan, raw)))
    return clouds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("seq", type=Path, help="sequence folder with velodyne/*.bin (and labels/ for --labels)")
    parser.add_argument("--topic", default="/velodyne_points")
    parser.add_argument("--answers", default="/completion_node/completed_map")
    parser.add_argument("--frame", default="velodyne")
    parser.add_argument("--rate", type=float, default=1.0, help="scans per second")
    parser.add_argument("--count", type=int, default=5, help="scans to publish (the sequence loops)")
    parser.add_argument("--labels", action="store_true", help="add the point labels as a `label` field")
    args = parser.parse_args()
    clouds = load_clouds(args.seq, args.labels)
    if not clouds:
        parser.error(f"no scans in {args.seq / 'velodyne'}")

    rclpy.init()
    node = Node("olsd_node_demo")
    sent: dict[int, float] = {}

    def on_answer(msg: PointCloud2) -> None:
        if msg.header.stamp.sec in sent:
            ms = (time.monotonic() - sent.pop(msg.header.stamp.sec)) * 1e3
            print(f"scan {msg.header.stamp.sec}: {msg.width * msg.height} voxels, answered in {ms:.0f} ms")

    publisher = node.create_publisher(PointCloud2, args.topic, qos_profile_sensor_data)
    node.create_subscription(PointCloud2, args.answers, on_answer, LATCHED)
    try:
        while publisher.get_subscription_count() == 0:
            print(f"waiting for a subscriber on {args.topic} ...", flush=True)
            rclpy.spin_once(node, timeout_sec=1.0)
        for i in range(args.count):
            header = Header(frame_id=args.frame)
            header.stamp.sec = i + 1
            sent[i + 1] = time.monotonic()
            publisher.publish(to_ros_cloud(clouds[i % len(clouds)], header))
            deadline = time.monotonic() + 1.0 / args.rate
            while time.monotonic() < deadline:
                rclpy.spin_once(node, timeout_sec=0.05)
        deadline = time.monotonic() + 5.0
        while sent and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        print(f"{len(sent)} of {args.count} scans unanswered (dropped by the node's queue, or the first "
              "best-effort message lost on discovery)")
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
