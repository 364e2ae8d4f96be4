"""`olsd soak`: real scans at R Hz over DDS into completion_node; memory, latency, drops (olsd_ros/node/soak.py)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from olsd_ros.models_dir import COMPLETION_STEPS


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("soak", help="real scans at R Hz over DDS into completion_node: memory over time, "
                              "latency, drops")
    p.add_argument("--model", type=Path, help="model dir (default: the shipped models/kitti)")
    p.add_argument("--count", type=int, default=1000, help="scans to replay (the sequence loops)")
    p.add_argument("--rate", type=float, default=10.0, help="scans per second")
    p.add_argument("--steps", type=int, default=COMPLETION_STEPS, help="structure and latent diffusion steps "
                   "of the node (default: the node's)")
    p.add_argument("--warmup", type=int, default=100, help="scans before the RSS baseline")
    p.add_argument("--sample", type=float, default=5.0, help="seconds between RSS samples")
    p.add_argument("--domain", type=int, default=None, help="ROS domain of the node and the replay (default 232)")
    p.add_argument("--seq", type=Path, default=None, help="SemanticKITTI sequence folder (default: the real "
                   "sample in test/data of a source checkout)")
    p.add_argument("--log", type=Path, default=Path("soak_node.log"), help="the node's output")
    p.add_argument("--mmap-threshold", type=int, default=0,
                   help="run the node with glibc's MALLOC_MMAP_THRESHOLD_ at this many bytes (0: the node's "
                        "own setting, 8 MiB pinned at start-up by olsd_ros.node.memory; glibc's dynamic "
                        "threshold would let the RSS floor ratchet up over the first thousand scans)")
    p.add_argument("--out", type=Path, help="write the JSON report here")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.node import soak

    return soak.main(args)
