"""`olsd eval BAG_OR_SEQUENCE`: offline evaluation through the pipeline (no DDS) with the official metric.

Writes OUT/report.json (after every frame), OUT/results/ (mcap bag of the node's output topics),
OUT/predictions/*.npz and OUT/frame_NNNNNN.png, then prints a summary table. See olsd_ros/eval/harness.py.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from olsd_ros.models_dir import (
    COMPLETION_CONDITIONING,
    COMPLETION_MASK_MODE,
    COMPLETION_MIN_SEEN,
    COMPLETION_STEPS,
    CONDITIONING_MODES,
    MASK_MODES,
)

if TYPE_CHECKING:
    from olsd_ros.eval.settings import EvalSettings


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("eval", help="score a method on a SemanticKITTI sequence or a ROS 2 bag",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", help="SemanticKITTI sequence folder (velodyne/, voxels/*.label) or ROS 2 bag folder")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--method", default="olsd", help="olsd (the pipeline), scan (the voxelized input alone) or "
                   "lmscnet (the regression baseline)")
    p.add_argument("--model", help="model dir with vae/, structure/, latent/ (olsd; lmscnet takes its lmscnet/), "
                   "or an lmscnet stage dir (e.g. models/kitti/lmscnet)")
    p.add_argument("--preset", default="kitti", help="scene preset of the scan baseline (olsd: the model's)")
    p.add_argument("--structure-steps", type=int, default=COMPLETION_STEPS,
                   help="DDIM steps of stage 1 (default 0: the model dir's measured default, as the node)")
    p.add_argument("--latent-steps", type=int, default=COMPLETION_STEPS,
                   help="DDIM steps of stage 2 (default 0: the model dir's measured default, as the node)")
    p.add_argument("--mask-mode", choices=MASK_MODES, default=COMPLETION_MASK_MODE,
                   help="what the scan pins: hit cells, or also ray-carved free cells (default)")
    add_conditioning_args(p)
    p.add_argument("--use-labels", action="store_true", help="feed the scans' point labels to the method (an "
                   "oracle: real drivers give none)")
    p.add_argument("--no-keep-observed", action="store_true", help="olsd: do not apply the scan's observation "
                   "(hits occupied, carved voxels empty, labels kept) to the decoded grid (ablation only)")
    p.add_argument("--structure", choices=("predicted", "truth"), default="predicted",
                   help="truth: the ground truth's coarse occupancy replaces stage 1 (olsd) or masks the prediction "
                   "(other methods): semantics given the structure, the paper's protocol")
    p.add_argument("--seed", type=int, default=0, help="sampling seed (the same for every frame)")
    p.add_argument("--num-samples", type=int, default=1, metavar="S", help="olsd: draw S completions per scan "
                   "(the first is scored; S > 1 costs ~S times and gives the per-voxel uncertainty the node "
                   "publishes)")
    p.add_argument("--max-range", type=float, default=80.0, help="drop points beyond this range (m)")
    p.add_argument("--min-range", type=float, default=0.0, help="drop points nearer than this to the sensor (m): "
                   "returns from the robot's own body, as the node's min_range")
    p.add_argument("--device", default="auto", help="auto, cpu or cuda[:N]")
    p.add_argument("--ground-truth", metavar="SEQ_DIR", help="bag input: sequence whose voxels/*.label match "
                   "the bag's clouds by index")
    p.add_argument("--accumulate", type=int, metavar="K", help="build ground truth from the labeled scans of "
                   "frames i-K..i+K (for sequences without voxel labels)")
    p.add_argument("--topic", help="bag input: the PointCloud2 topic (default: the bag's only one)")
    p.add_argument("--odom-frame", default="odom", help="bag input with --accumulate: TF parent of the poses")
    p.add_argument("--frames", type=int, help="evaluate at most N frames")
    p.add_argument("--png-every", type=int, default=5, help="a BEV PNG every Nth evaluated frame (0: none)")
    p.add_argument("--resume", action="store_true", help="continue the interrupted run in OUT")
    p.add_argument("--overwrite", action="store_true", help="discard an earlier run in OUT")
    p.add_argument("--quiet", action="store_true", help="no per-frame lines")
    p.add_argument("--fused", action="store_true", help="sequence input: fuse every completion into one map in "
                   "the odometry frame (the node's fusion) and score the final map, beside the raw scans fused "
                   "and the per-scan completions (OUT/fused.json, OUT/fused.png)")
    p.add_argument("--fuse-every", type=int, default=1, metavar="N",
                   help="--fused: fuse every N-th scan only (the truth still takes all: held-out space)")
    p.set_defaults(func=run)


def add_conditioning_args(p: argparse.ArgumentParser) -> None:
    """--conditioning, --guidance, --min-seen, --no-segment, --no-refine (shared by `olsd eval` and `olsd complete`)."""
    p.add_argument("--conditioning", choices=CONDITIONING_MODES, default=COMPLETION_CONDITIONING,
                   help="both stages: learned (scan-conditioned models), blend (training-free blending), both; "
                   "auto (default): each stage's measured default where its model is scan-conditioned, else blend")
    p.add_argument("--guidance", type=float, default=1.0, help="classifier-free guidance scale of a learned "
                   "conditioning (1: none)")
    p.add_argument("--min-seen", type=float, default=COMPLETION_MIN_SEEN, help="stage 2 blending pins a cell's "
                   "latent to its encoded hits only when the scan saw this share of its voxels (default "
                   f"{COMPLETION_MIN_SEEN}; 0: every non-empty cell)")
    p.add_argument("--no-segment", action="store_true", help="olsd without scan labels: do not label the hit "
                   "voxels with the model dir's segmentation front end (segment/)")
    p.add_argument("--no-refine", action="store_true", help="olsd without the model dir's refinement head "
                   "(refine/): the decoded completion as it is")


def settings(args: argparse.Namespace) -> EvalSettings:
    """EvalSettings from parsed arguments."""
    from olsd_ros.eval.settings import EvalSettings
    from olsd_ros.eval.sources import SourceOptions

    source = SourceOptions(args.ground_truth, args.accumulate, args.odom_frame, args.topic, args.max_range)
    return EvalSettings(args.input, args.out, method=args.method, model=args.model, preset=args.preset,
                        structure_steps=args.structure_steps, latent_steps=args.latent_steps,
                        mask_mode=args.mask_mode, conditioning=args.conditioning, guidance=args.guidance,
                        segment=not args.no_segment, refine=not args.no_refine, min_seen=args.min_seen,
                        use_labels=args.use_labels,
                        keep_observed=not args.no_keep_observed,
                        structure=args.structure,
                        seed=args.seed, num_samples=args.num_samples, max_range=args.max_range, device=args.device,
                        min_range=args.min_range,
                        frames=args.frames,
                        png_every=args.png_every, resume=args.resume, overwrite=args.overwrite, source=source)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.eval.harness import evaluate
    from olsd_ros.eval.report import summary_table

    if args.fused:
        from olsd_ros.eval.fused import evaluate_fused, fused_table

        print(fused_table(evaluate_fused(settings(args), args.fuse_every, progress=not args.quiet)))
        print(f"report: {args.out}/fused.json, picture: {args.out}/fused.png")
        return 0

    summary = evaluate(settings(args), progress=not args.quiet)
    print(summary_table(summary))
    print(f"report: {args.out}/report.json, results bag: {args.out}/results")
    return 0 if summary["failed"] == 0 else 1  # failed frames are in the report; exit 1 flags them
