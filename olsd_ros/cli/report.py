"""`olsd report OUT [OUT ...]`: the scores of several `olsd eval` runs pooled (e.g. one run per sequence of a
held-out set): their frames and confusion matrices summed, so IoU / mIoU are over all voxels, not a mean of
per-run figures. Prints the summary table; `--json FILE` writes the pooled summary."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("report", help="pool the scores of several `olsd eval` runs",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", help="--out folders of `olsd eval` runs (each holds report.json)")
    p.add_argument("--preset", default="kitti", help="scene preset of the runs' models (class names)")
    p.add_argument("--json", metavar="FILE", help="also write the pooled summary as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from olsd_ros.data.atomic import write_text
    from olsd_ros.eval.report import pooled, summary_table
    from olsd_ros.spec import get_spec

    names = get_spec(args.preset).taxonomy.class_names
    summary = pooled([Path(r) / "report.json" for r in args.runs], names).summary()
    print(summary_table(summary))
    if args.json:
        write_text(Path(args.json), json.dumps(summary, indent=1) + "\n")
        print(f"pooled summary: {args.json}")
    return 0
