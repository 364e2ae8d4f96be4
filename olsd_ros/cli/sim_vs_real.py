"""`olsd sim-vs-real --real SEQ... --synthetic SEQ... --out DIR`: synthetic scans against real ones."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("sim-vs-real", help="compare synthetic and real scans (points, rings, ranges, "
                              "ground, classes, intensity) with plots")
    p.add_argument("--real", nargs="+", type=Path, required=True, help="real SemanticKITTI sequence folders")
    p.add_argument("--synthetic", nargs="+", type=Path, required=True, help="synthetic sequence folders")
    p.add_argument("--out", type=Path, required=True, help="output folder (json, png)")
    p.add_argument("--scans", type=int, default=10, help="scans per sequence")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.bench.sim_real import compare, markdown

    print(markdown(compare(args.real, args.synthetic, args.out, args.scans)))
    print(f"\nfigures: {args.out / 'sim_vs_real.png'}, {args.out / 'bev.png'}")
    return 0
