"""`olsd vae eval --model DIR --data DIR`: reconstruction quality of a trained VAE, as JSON."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("vae", help="VAE tools")
    sub = p.add_subparsers(dest="vae_command", required=True)
    e = sub.add_parser("eval", help="reconstruct held-out ground truth and score it (JSON on stdout)")
    e.add_argument("--model", required=True, help="VAE stage directory (config.yaml + model.safetensors) or a "
                   "pipeline model dir holding vae/ (e.g. models/kitti)")
    e.add_argument("--data", required=True, help="root holding sequences/<seq>/voxels/*.label")
    e.add_argument("--sequences", nargs="+", help="sequences to score (default: all under data/sequences)")
    e.add_argument("--frames", type=int, help="score at most this many frames")
    e.add_argument("--device", default="auto", help="auto, cpu or cuda[:N]")
    e.add_argument("--decoder-precision", choices=("auto", "float32", "bfloat16"), default="auto",
                   help="the patch decoder's GEMMs; auto: a pipeline model dir's decoder_bf16 (defaults.yaml), "
                   "float32 for a stage dir; bfloat16 applies only where the device supports it natively")
    e.set_defaults(func=run_eval)


def run_eval(args: argparse.Namespace) -> int:
    import json
    import sys
    from pathlib import Path

    from olsd_ros.checkpoint import read_config
    from olsd_ros.config import resolve_device
    from olsd_ros.data.ssc_dataset import SemanticGridDataset
    from olsd_ros.models_dir import decoder_bf16, stage_dir
    from olsd_ros.spec import get_spec
    from olsd_ros.vae.evaluate import evaluate_reconstruction
    from olsd_ros.vae.pretrained import load_vae

    device = resolve_device(args.device)
    model_dir = stage_dir(args.model, "vae")
    spec = get_spec(str(read_config(model_dir).get("spec")))
    model = load_vae(model_dir, device, spec.name)
    low = {"float32": False, "bfloat16": True}.get(args.decoder_precision)
    if low is None:  # auto: a pipeline dir's setting, float32 for a stage dir
        low = model_dir != Path(args.model) and decoder_bf16(args.model)
    if low and not model.use_bf16_decoding(True):
        print(f"note: {device} has no native bfloat16 GEMMs; the patch decoder runs in float32", file=sys.stderr)
    low = model.patch_decoder.low_precision
    sequences = args.sequences or sorted(p.name for p in (Path(args.data) / "sequences").iterdir() if p.is_dir())
    data = SemanticGridDataset(args.data, sequences, spec, augment=False)
    n = len(data) if args.frames is None else min(args.frames, len(data))
    scores = evaluate_reconstruction(model, (data[i][None] for i in range(n)), device, spec.taxonomy.class_names)
    print(json.dumps({"frames": n, "sequences": sequences, "decoder_bf16": low, **scores}, indent=1))
    return 0
