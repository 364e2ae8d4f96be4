"""`olsd bag from-kitti SEQ_DIR OUT_DIR` (a SemanticKITTI sequence -> ROS 2 bag) and `olsd bag info BAG`."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("bag", help="write KITTI-style ROS 2 bags and inspect bags")
    commands = p.add_subparsers(dest="bag_command", required=True, metavar="BAG_COMMAND")

    kitti = commands.add_parser("from-kitti", help="convert a SemanticKITTI sequence folder to a ROS 2 bag")
    kitti.add_argument("seq_dir", help="sequence folder (velodyne/, calib.txt, poses.txt, times.txt, labels/)")
    kitti.add_argument("out_dir", help="bag folder to create")
    kitti.add_argument("--storage", choices=("mcap", "sqlite3"), default="mcap", help="rosbag2 storage (mcap)")
    kitti.add_argument("--topic", default="/velodyne_points", help="PointCloud2 topic (/velodyne_points)")
    kitti.add_argument("--frame", default="velodyne", help="sensor frame id (velodyne)")
    kitti.add_argument("--odom-frame", default="odom", help="fixed frame of /tf (odom)")
    kitti.add_argument("--with-labels", action="store_true", help="add the point labels as a uint32 'label' field")
    kitti.add_argument("--overwrite", action="store_true", help="replace an existing bag at OUT_DIR")
    kitti.set_defaults(func=run_from_kitti)

    info = commands.add_parser("info", help="storage, duration and topics of a ROS 2 bag")
    info.add_argument("bag", help="bag folder (with metadata.yaml)")
    info.add_argument("--json", action="store_true", help="print JSON instead of text")
    info.set_defaults(func=run_info)


def run_from_kitti(args: argparse.Namespace) -> int:
    from olsd_ros.data.bags import bag_info, write_kitti_bag

    out = write_kitti_bag(args.seq_dir, args.out_dir, storage=args.storage, topic=args.topic, frame=args.frame,
                          odom_frame=args.odom_frame, with_labels=args.with_labels, overwrite=args.overwrite)
    print(format_info(bag_info(out)))
    return 0


def format_info(info: dict) -> str:
    """Human-readable summary of a `bag_info` dict."""
    lines = [
        f"bag:      {info['path']}",
        f"storage:  {info['storage']}",
        f"duration: {info['duration_s']:.3f} s",
        f"start:    {info['start_ns']} ns",
        f"messages: {info['message_count']}",
        "topics:",
    ]
    width = max((len(name) for name in info["topics"]), default=0)
    lines += [f"  {name:<{width}}  {t['count']:>7}  {t['type']}" for name, t in info["topics"].items()]
    return "\n".join(lines)


def run_info(args: argparse.Namespace) -> int:
    import json

    from olsd_ros.data.bags import bag_info

    info = bag_info(args.bag)
    print(json.dumps(info, indent=2) if args.json else format_info(info))
    return 0
