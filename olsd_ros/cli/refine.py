"""`olsd refine eval --head DIR --cache DIR --sequences ...`: a refinement head's scores per threshold on
cached validation frames, a Markdown table."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("refine", help="refinement-head tools")
    sub = p.add_subparsers(dest="refine_command", required=True)
    e = sub.add_parser("eval", help="IoU / mIoU of a refinement head per threshold on cached frames")
    e.add_argument("--head", required=True, help="refine stage dir (a run's model/) or a model dir holding refine/")
    e.add_argument("--cache", required=True, help="refinement cache made from the head's upstream models")
    e.add_argument("--sequences", nargs="+", required=True, help="cached sequences to score (validation ones)")
    e.add_argument("--thresholds", type=float, nargs="+", default=[0.4, 0.45, 0.5, 0.55, 0.6],
                   help="occupancy thresholds (share of probability on the non-empty classes)")
    e.add_argument("--mirror", action="store_true", help="average with the head's view of the mirror image in y")
    e.add_argument("--device", default="auto", help="auto, cpu or cuda[:N]")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.set_defaults(func=run_eval)


def run_eval(args: argparse.Namespace) -> int:
    from olsd_ros.config import resolve_device
    from olsd_ros.errors import OlsdError
    from olsd_ros.models_dir import stage_dir
    from olsd_ros.refine.evaluate import threshold_scores
    from olsd_ros.refine.pretrained import load_head

    if any(not 0.0 < t < 1.0 for t in args.thresholds):
        raise OlsdError(f"--thresholds must lie in (0, 1), got {args.thresholds}")
    head, upstream = load_head(stage_dir(args.head, "refine"))
    scores = threshold_scores(head, upstream, args.cache, args.sequences, args.thresholds,
                              resolve_device(args.device), progress=not args.quiet, mirror=args.mirror)
    mirrored = ", mirrored" if args.mirror else ""
    print(f"{args.head} on {args.cache} {' '.join(args.sequences)}{mirrored} (shipped threshold {head.threshold:g})\n")
    print("| threshold | IoU | mIoU | precision | recall |\n|---|---|---|---|---|")
    for t, s in scores.items():
        name = "input completion" if t is None else f"{t:g}"
        print(f"| {name} | {100 * s['iou_completion']:.2f} | {100 * s['miou']:.2f} | "
              f"{100 * s['precision']:.2f} | {100 * s['recall']:.2f} |")
    return 0
