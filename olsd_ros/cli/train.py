"""`olsd train STAGE --config CONFIG.yaml [--resume | --init-from DIR]`: train one stage (DDP under torchrun)."""

from __future__ import annotations

import argparse
import importlib

# stage -> "module:Task class"; each task builds its model and datasets from a TrainConfig
TASKS = {
    "vae": "olsd_ros.vae.task:VAETask",
    "structure": "olsd_ros.structure.task:StructureTask",
    "latent": "olsd_ros.latent.task:LatentTask",
    "lmscnet": "olsd_ros.lmscnet.task:LMSCNetTask",
    "segment": "olsd_ros.segment.task:SegmentTask",
    "refine": "olsd_ros.refine.task:RefineTask",
}


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("train", help="train a stage (vae, structure, latent, segment, refine) or the "
                                            "lmscnet baseline",
                              description="Runs on CPU or CUDA; under `torchrun --nproc_per_node N` it trains "
                                          "with DDP (gloo on CPU, nccl on CUDA) without changes.")
    p.add_argument("stage", choices=sorted(TASKS), help="which model to train")
    p.add_argument("--config", required=True, help="training config YAML")
    p.add_argument("--out", help="output folder (overrides the config's `out`)")
    p.add_argument("--device", help="auto, cpu or cuda[:N] (overrides the config)")
    p.add_argument("--seed", type=int, help="run seed (overrides the config's: e.g. a second run of a config "
                                            "continued from its first one's weights, on other crops)")
    p.add_argument("--resume", action="store_true", help="continue from OUT/train_state if present")
    p.add_argument("--init-from", metavar="STAGE_DIR",
                   help="start from a trained model of this stage (e.g. models/kitti/vae); fresh optimizer")
    p.add_argument("--no-progress", action="store_true", help="no tqdm bar (logs still go to metrics.jsonl)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.config import ConfigError
    from olsd_ros.train.config import load_config
    from olsd_ros.train.trainer import Trainer

    cfg = load_config(args.config, {"out": args.out, "device": args.device, "seed": args.seed})
    if cfg.stage != args.stage:
        raise ConfigError(f"{args.config}: stage is {cfg.stage!r}, but `olsd train {args.stage}` was asked")
    module, name = TASKS[args.stage].split(":")
    task = getattr(importlib.import_module(module), name)(cfg)
    model_dir = Trainer(cfg, task, progress=not args.no_progress).fit(resume=args.resume, init_from=args.init_from)
    print(f"model written to {model_dir}")
    return 0
