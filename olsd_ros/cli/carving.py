"""`olsd carving SEQ [SEQ ...]`: each carving margin rule against a sequence's voxel ground truth; with `--exact`,
the online carving against the exact ray traversal on every scan (no truth needed: real sequences too)."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from olsd_ros.spec import SceneSpec


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    from olsd_ros.grid.carving import MARGINS

    p = subparsers.add_parser("carving", help="score the ray carving rules against voxel ground truth")
    p.add_argument("sequences", nargs="+", help="SemanticKITTI sequence folders with voxels/*.label")
    p.add_argument("--preset", default="kitti", help="scene preset (kitti, indoor)")
    p.add_argument("--margins", nargs="+", choices=MARGINS, default=list(MARGINS), help="margin rules to score")
    p.add_argument("--reach", type=int, default=1, help="range-image neighbour reach (the applied carving: 1)")
    p.add_argument("--exact", action="store_true",
                   help="compare with the exact ray traversal on every scan (agreement, free voxels, time)")
    p.add_argument("--max-frames", type=int, default=None, help="with --exact: the first N scans of each sequence")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from olsd_ros.eval.carving_check import CarvingCounts, carving_counts
    from olsd_ros.spec import get_spec

    spec = get_spec(args.preset)
    if args.exact:
        return _against_traversal(args, spec)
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


def _against_traversal(args: argparse.Namespace, spec: SceneSpec) -> int:
    """Print, per sequence and margin, the online carving's agreement with the exact traversal and both times."""
    import numpy as np
    from tqdm import tqdm

    from olsd_ros.eval.carving_check import TraversalAgreement, traversal_agreement

    print("| sequence | margin | scans | same state | hit voxels differing | online free also traversal free "
          "| traversal free also online free | online ms (median) | traversal ms (median) |\n" + "|---" * 9 + "|")
    for seq in args.sequences:
        pooled = {m: TraversalAgreement() for m in args.margins}
        times: dict[str, list[tuple[float, float]]] = {m: [] for m in args.margins}
        frames = traversal_agreement(seq, spec, tuple(args.margins), args.reach, max_frames=args.max_frames)
        for _, per_margin in tqdm(frames, desc=seq, leave=False):
            for m, a in per_margin.items():
                pooled[m] += a
                times[m].append((a.online_s, a.exact_s))
        for m, a in pooled.items():
            online_ms, exact_ms = (1000 * np.median(t) for t in zip(*times[m], strict=True))
            print(f"| {seq} | {m} | {len(times[m])} | {100 * a.agreement:.2f}% | {a.hits_differ} "
                  f"| {100 * a.free_precision:.1f}% | {100 * a.free_recall:.1f}% | {online_ms:.0f} | {exact_ms:.0f} |")
    return 0
