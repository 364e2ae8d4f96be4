"""`olsd replay BAG`: publish a bag's PointCloud2, Odometry, /tf and /tf_static (and /clock) into a live ROS 2 graph.

Large clouds need a bigger Fast DDS shared-memory segment:
  export FASTRTPS_DEFAULT_PROFILES_FILE=<repo>/launch_configs/fastdds_large_data.xml
Nodes that should follow the bag's time: --clock here, use_sim_time:=true there. Ctrl-C stops cleanly.
"""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("replay", help="publish a bag into a live ROS 2 graph at its recorded rate",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("bag", help="ROS 2 bag folder (mcap or sqlite3)")
    p.add_argument("--rate", type=float, default=1.0, help="playback speed factor (2.0: twice as fast)")
    p.add_argument("--topic", help="the PointCloud2 topic to play (default: all of the bag's PointCloud2 topics)")
    p.add_argument("--clock", action="store_true", help="also publish /clock (bag time) for use_sim_time")
    p.add_argument("--clock-hz", type=float, default=20.0, help="/clock rate between messages")
    p.add_argument("--loop", action="store_true", help="play again and again until Ctrl-C")
    p.add_argument("--delay", type=float, default=0.5, help="seconds to wait before playing (discovery)")
    p.add_argument("--wait-subscribers", type=int, default=0, metavar="N",
                   help="first wait (up to 30 s) until each cloud topic has N subscribers")
    p.add_argument("--odom-to", metavar="TOPIC",
                   help="publish the bag's /odom under this name, e.g. /completion_node/odom (the node's ~/odom)")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import signal

    from olsd_ros.replay import ReplayOptions, replay

    # Ctrl-C must stop the player even when the parent left SIGINT ignored or blocked (e.g. a supervisor)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    signal.signal(signal.SIGINT, signal.default_int_handler)

    opts = ReplayOptions(args.rate, args.topic, args.clock, args.loop, args.clock_hz, args.wait_subscribers,
                         30.0, args.delay, not args.no_progress, odom_to=args.odom_to)
    stats = replay(args.bag, opts)
    for topic, why in stats.skipped.items():
        print(f"skipped {topic}: {why}")
    counts = ", ".join(f"{topic} {n}" for topic, n in stats.published.items()) or "nothing"
    ending = "stopped by Ctrl-C" if stats.interrupted else f"{stats.passes} pass(es)"
    print(f"published {counts} ({ending})")
    return 0
