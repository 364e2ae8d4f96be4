"""`olsd` entry point: dispatches to the subcommand modules of olsd_ros.cli.

Each subcommand module defines `add_parser(subparsers)`, which registers its parser and sets
`func` to a `run(args) -> int`. Heavy imports (torch, rosbags) happen inside `run`.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from olsd_ros.errors import OlsdError

SUBCOMMANDS = ("voxelize", "synth", "bag", "render", "train", "vae", "structure", "segment", "refine", "completion",
               "eval", "report", "replay", "bench", "demo", "soak", "sim_vs_real", "carving")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="olsd", description="Octree latent semantic diffusion tools.")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(f"olsd_ros.cli.{name}").add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    try:
        return _dispatch(argv)
    except BrokenPipeError:  # the reader of stdout went away (`olsd report | head`): stop quietly, like a C tool
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # the exit's flush must not raise again
        return 141  # 128 + SIGPIPE


def _dispatch(argv: list[str] | None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except OlsdError as exc:
        print(f"olsd {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"olsd {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
