"""`olsd segment eval --model DIR --data DIR`: the front end's labels at the hit voxels of held-out scans, per class,
as JSON."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("segment", help="segmentation front-end tools")
    sub = p.add_subparsers(dest="segment_command", required=True)
    e = sub.add_parser("eval", help="hit accuracy and per-class IoU of the front end's hit labels (JSON on stdout)")
    e.add_argument("--model", required=True, help="segment stage dir or a pipeline model dir holding segment/")
    e.add_argument("--data", required=True, help="root holding sequences/<seq>/velodyne and voxels")
    e.add_argument("--sequences", nargs="+", required=True, help="held-out sequences")
    e.add_argument("--device", default="auto", help="auto, cpu or cuda[:N]")
    e.set_defaults(func=run_eval)


def run_eval(args: argparse.Namespace) -> int:
    import json

    from tqdm import tqdm

    from olsd_ros.lmscnet.dataset import ScanCompletionDataset
    from olsd_ros.models_dir import stage_dir
    from olsd_ros.segment.model import Segmenter
    from olsd_ros.segment.task import hit_class_iou, hit_confusion, hit_scores
    from olsd_ros.spec import get_spec

    segmenter = Segmenter.from_pretrained(stage_dir(args.model, "segment"), args.device)
    spec = get_spec(segmenter.spec)
    data = ScanCompletionDataset(args.data, args.sequences, spec, augment=False)
    pairs = (data.load(i) for i in tqdm(range(len(data)), desc="segment eval", leave=False))
    confusion = hit_confusion(segmenter, pairs, spec.num_classes)
    print(json.dumps({"frames": len(data), "sequences": args.sequences, **hit_scores(confusion),
                      "hit_iou": hit_class_iou(confusion, spec.taxonomy.class_names)}, indent=1))
    return 0
