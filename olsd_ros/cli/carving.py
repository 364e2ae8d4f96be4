"""`olsd carving SEQ [SEQ ...]`: each carving margin rule against a sequence's voxel ground truth."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    from olsd_ros.grid.carving import MARGINS

    p = subparsers.add_parser("carving", help="score the ray carving rules against voxel ground truth")
    p.add_argument("sequences", nargs="+", help="SemanticKITTI sequence folders with voxels/*.label")
    p.add_argument("--preset", default="kitti", help="scene preset (kitti, indoor)")
    p.add_argument("--margins", nargs="+", choices=MARGINS, default=list(MARGINS), help="margin rules to score")
    p.add_argument("--reach", type=int, default=1, help="range-image neighbour reach (the applied carving: 1)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from olsd_ros.eval.carving_check import CarvingCounts, carving_counts
    from olsd_ros.spec import get_spec

    spec = get_spec(args.preset)
    total = {m: CarvingCounts() for m in args.margins}
    print("| sequence | margin | truth occupied carved | truth free carved |\n|---|---|---|---|")
    for seq in args.sequences:
        pooled = {m: CarvingCounts() for m in args.margins}
        for _, counts in tqdm(carving_counts(seq, spec, tuple(args.margins), args.reach), desc=seq, leave=False):
            for m, c in counts.items():
                pooled[m] += c
                total[m] += c
        for m, c in pooled.items():
            print(f"| {seq} | {m} | {100 * c.false_free:.1f}% | {100 * c.free_proved:.1f}% |")
    for m, c in total.items():
        print(f"| all | {m} | {100 * c.false_free:.1f}% | {100 * c.free_proved:.1f}% |")
    return 0
