"""`olsd demo`: semantic scene completion end to end, the node over DDS (olsd_ros/node/demo.py)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from olsd_ros.models_dir import COMPLETION_STEPS


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("demo", help="online semantic scene completion end to end: synthetic sequence -> "
                              "bag -> completion_node over DDS -> scores")
    p.add_argument("--out", type=Path, default=Path("demo_out"), help="output folder (replaced)")
    p.add_argument("--model", type=Path, default=None, help="model dir (vae/, structure/, latent/); "
                   "default: the shipped models/kitti")
    p.add_argument("--frames", type=int, default=8, help="frames to synthesize and replay")
    p.add_argument("--gt-every", type=int, default=2, help="a ground-truth frame every n frames")
    p.add_argument("--steps", type=int, default=COMPLETION_STEPS, help="diffusion steps of each stage "
                   "(default: the node's)")
    p.add_argument("--seed", type=int, default=7, help="seed of the synthetic scene")
    p.add_argument("--with-labels", action="store_true", help="oracle: write the dataset's point labels into "
                   "the bag as a `label` field, which the node then uses (real drivers give none)")
    p.add_argument("--startup-timeout", type=float, default=180.0, help="s for the node to come up")
    p.add_argument("--timeout", type=float, default=300.0, help="s to wait for each scan's answer")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.node import demo

    return demo.main(args)
