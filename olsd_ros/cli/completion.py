"""`olsd complete`, `olsd generate`, `olsd extend`: the pipeline on files.

Outputs are SemanticKITTI voxel label files (uint16 raw ids, 256x256x32 for kitti), inverse-mapped
from learning ids as the official evaluation expects; `--png` adds a bird's-eye picture.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from olsd_ros.cli.eval import add_conditioning_args
from olsd_ros.models_dir import COMPLETION_MASK_MODE, COMPLETION_STEPS, MASK_MODES
from olsd_ros.options import SamplingOptions

if TYPE_CHECKING:
    from olsd_ros.diffusion import RePaint
    from olsd_ros.pipeline import Completion, CompletionPipeline


def _common(p: argparse.ArgumentParser, steps: int = 10, shown: str | None = None) -> None:
    p.add_argument("--model", required=True, help="model dir with vae/, structure/, latent/ (e.g. models/kitti)")
    p.add_argument("--out", required=True, help="output voxel .label file (uint16 raw ids)")
    shown = shown or ("the model dir's defaults.yaml" if steps == 0 else str(steps))
    p.add_argument("--structure-steps", type=int, default=steps, help=f"DDIM steps of stage 1 (default {shown})")
    p.add_argument("--latent-steps", type=int, default=steps, help=f"DDIM steps of stage 2 (default {shown})")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--samples", type=int, default=1, help="samples; >1 also writes OUT.uncertainty.npy")
    p.add_argument("--repaint", type=int, nargs=2, metavar=("JUMP", "N"), help="RePaint jump length and count")
    p.add_argument("--device", default="auto", help="auto, cpu or cuda[:N]")
    p.add_argument("--png", help="also write a bird's-eye PNG")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    c = subparsers.add_parser("complete", help="complete one scan into a semantic voxel grid")
    c.add_argument("scan", help="scan .bin (float32 x,y,z,intensity, sensor frame)")
    c.add_argument("--labels", help="point labels .label (raw ids) to anchor the semantics")
    c.add_argument("--mask-mode", choices=MASK_MODES, default=COMPLETION_MASK_MODE)
    c.add_argument("--max-range", type=float, default=80.0, help="drop points beyond this range (m)")
    c.add_argument("--min-range", type=float, default=0.0,
                   help="drop points nearer than this (m): returns from the robot's own body (0: keep all)")
    add_conditioning_args(c)
    _common(c, COMPLETION_STEPS)
    c.set_defaults(func=run_complete)
    g = subparsers.add_parser("generate", help="generate a scene unconditionally")
    g.add_argument("--structure-from", metavar="SCENE",
                   help="voxel .label file (uint16 raw ids): fill its coarse structure instead of stage 1's (stage "
                        "2 alone on a given layout)")
    _common(g, 0, "the model dir's defaults.yaml generation_*_steps, else 10")
    g.set_defaults(func=run_generate)
    e = subparsers.add_parser("extend", help="outpaint a scene beyond its +x border")
    e.add_argument("scene", help="voxel .label file (uint16 raw ids) of the scene to extend")
    e.add_argument("--shift-x", type=int, default=128, help="voxels to move the scene towards -x")
    _common(e)
    e.set_defaults(func=run_extend)


def _repaint(args: argparse.Namespace) -> RePaint | None:
    from olsd_ros.diffusion import RePaint

    return RePaint(*args.repaint) if args.repaint else None


def _write(args: argparse.Namespace, pipeline: CompletionPipeline, result: Completion, title: str) -> int:
    import numpy as np

    from olsd_ros.data import semantickitti as sk

    tax = pipeline.spec.taxonomy
    sk.write_voxel_labels(args.out, tax.to_raw(result.grid))
    if result.uncertainty is not None:
        np.save(f"{args.out}.uncertainty.npy", result.uncertainty)
    if args.png:
        from olsd_ros.viz.bev import grid_bev, save_panels

        panels = [("input", grid_bev(result.observed, tax))] if result.observed.any() else []
        panels.append((title, grid_bev(result.grid, tax)))
        save_panels(args.png, panels, tax, pipeline.spec, np.unique(result.grid))
    timings = ", ".join(f"{k} {v:.0f} ms" for k, v in result.timings_ms.items())
    print(f"{args.out}: {int((result.grid > 0).sum())} occupied voxels ({timings})")
    for note in result.notes:
        print(f"note: {note}")
    return 0


def run_complete(args: argparse.Namespace) -> int:
    import numpy as np

    from olsd_ros.data import semantickitti as sk
    from olsd_ros.pipeline import CompletionPipeline

    pipeline = CompletionPipeline.from_pretrained(args.model, args.device)
    scan = sk.read_scan(args.scan)
    labels = None
    if args.labels:
        labels = pipeline.spec.taxonomy.to_learning(sk.read_point_labels(args.labels, len(scan)), args.labels)
    near = np.linalg.norm(scan[:, :3], axis=1) <= args.min_range if args.min_range > 0 else np.zeros(len(scan), bool)
    scan, labels = scan[~near], None if labels is None else labels[~near]  # NaN rows stay for the pipeline's count
    opts = SamplingOptions(args.structure_steps, args.latent_steps, args.mask_mode, _repaint(args), args.seed,
                           args.samples, args.conditioning, args.guidance, args.min_seen)
    result = pipeline.complete(scan[:, :3], labels, opts, max_range=args.max_range, segment=not args.no_segment,
                               refine=not args.no_refine)
    if near.any():
        result.notes.insert(0, f"dropped {int(near.sum())} points within --min-range {args.min_range} m")
    return _write(args, pipeline, result, "completion")


def run_generate(args: argparse.Namespace) -> int:
    from olsd_ros.pipeline import CompletionPipeline

    pipeline = CompletionPipeline.from_pretrained(args.model, args.device)
    structure = None
    if args.structure_from:
        from olsd_ros.data.ssc_dataset import read_scene
        from olsd_ros.grid import voxelize as vz

        structure = vz.grid_structure(read_scene(args.structure_from, pipeline.spec), pipeline.spec)
    result = pipeline.generate(args.seed, args.structure_steps, args.latent_steps, args.samples, structure)
    return _write(args, pipeline, result, "generated")


def run_extend(args: argparse.Namespace) -> int:
    from olsd_ros.data.ssc_dataset import read_scene
    from olsd_ros.pipeline import CompletionPipeline

    pipeline = CompletionPipeline.from_pretrained(args.model, args.device)
    scene = read_scene(args.scene, pipeline.spec)
    result = pipeline.extend(scene, args.shift_x, args.seed, args.structure_steps, args.latent_steps,
                             _repaint(args), args.samples)
    return _write(args, pipeline, result, "extended")
