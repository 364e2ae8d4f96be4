"""`olsd structure eval --model DIR --data DIR`: stage 1 alone on held-out scans (coarse-cell IoU), a Markdown table."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    from olsd_ros.grid.carving import MARGINS

    p = subparsers.add_parser("structure", help="structure-stage tools")
    sub = p.add_subparsers(dest="structure_command", required=True)
    e = sub.add_parser("eval", help="coarse-cell IoU of stage 1 on held-out scans, per conditioning and steps")
    e.add_argument("--model", required=True, help="structure stage dir or a pipeline model dir holding structure/")
    e.add_argument("--blend-model", help="another structure model scored in blend mode (e.g. an unconditional one)")
    e.add_argument("--data", required=True, help="root holding sequences/<seq>/velodyne and voxels")
    e.add_argument("--sequences", nargs="+", required=True, help="held-out sequences")
    e.add_argument("--steps", type=int, nargs="+", default=[1, 3, 10], help="DDIM step counts")
    e.add_argument("--guidance", type=float, nargs="+", default=[1.0, 2.0], help="guidance scales (learned)")
    e.add_argument("--carving-margin", choices=MARGINS,
                   help="ray-carving rule of the scan features (default: the model dir's defaults.yaml, else voxel)")
    e.add_argument("--device", default="auto", help="auto, cpu or cuda[:N]")
    e.set_defaults(func=run_eval)


def run_eval(args: argparse.Namespace) -> int:
    from olsd_ros.config import resolve_device
    from olsd_ros.models_dir import carving_margin, stage_dir
    from olsd_ros.spec import get_spec
    from olsd_ros.structure.evaluate import coarse_iou, held_out_frames
    from olsd_ros.structure.model import StructureModel

    device = resolve_device(args.device)
    model = StructureModel.from_pretrained(stage_dir(args.model, "structure"), device)
    margin = args.carving_margin or carving_margin(args.model)
    frames = held_out_frames(args.data, args.sequences, get_spec(str(model.spec)), margin)
    runs = [("scan alone (hit cells)", None, "", 0, 1.0)]
    if args.blend_model:
        other = StructureModel.from_pretrained(stage_dir(args.blend_model, "structure"), device)
        runs += [(f"blend ({args.blend_model})", other, "blend", n, 1.0) for n in args.steps]
    modes = ("learned", "both", "blend") if model.conditional else ("blend",)
    for mode in modes:
        for w in args.guidance if mode == "learned" else [1.0]:
            name = mode if w == 1.0 else f"{mode}, guidance {w:g}"
            runs += [(name, model, mode, n, w) for n in args.steps]
    print(f"{len(frames)} frames of {args.data} {' '.join(args.sequences)}\n")
    print("| stage 1 | DDIM steps | coarse IoU | ms per scan |\n|---|---|---|---|")
    for name, m, mode, steps, w in runs:
        iou, ms = coarse_iou(m, frames, mode, steps, w)
        print(f"| {name} | {steps or '-'} | {iou:.3f} | {ms:.0f} |", flush=True)
    return 0
