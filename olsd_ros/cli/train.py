"""`olsd train STAGE --config CONFIG.yaml [--resume | --init-from DIR]`: train one stage (DDP under torchrun)."""

from __future__ import annotations

import argparse
import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from olsd_ros.train.trainer import Trainer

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
    p.add_argument("--max-wall-s", type=float, metavar="S",
                   help="stop (evaluate, save, export) once the steps took S seconds (overrides the config's "
                        "train.max_wall_s: a part that fits the time left)")
    p.add_argument("--resume", action="store_true", help="continue from OUT/train_state if present")
    p.add_argument("--init-from", metavar="STAGE_DIR",
                   help="start from a trained model of this stage (e.g. models/kitti/vae); fresh optimizer")
    p.add_argument("--no-progress", action="store_true", help="no tqdm bar (logs still go to metrics.jsonl)")
    p.add_argument("--throughput", type=int, metavar="STEPS",
                   help="measure this many training steps (after 2 warm-up ones) and print seconds per step by "
                        "part; trains nothing to disk")
    p.add_argument("--profile", type=int, default=0, metavar="ROWS",
                   help="with --throughput: also print the ROWS operators of most self CPU time")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.config import ConfigError
    from olsd_ros.train.config import load_config
    from olsd_ros.train.trainer import Trainer

    cfg = load_config(args.config, {"out": args.out, "device": args.device, "seed": args.seed},
                      {"max_wall_s": args.max_wall_s})
    if cfg.stage != args.stage:
        raise ConfigError(f"{args.config}: stage is {cfg.stage!r}, but `olsd train {args.stage}` was asked")
    module, name = TASKS[args.stage].split(":")
    task = getattr(importlib.import_module(module), name)(cfg)
    trainer = Trainer(cfg, task, progress=not args.no_progress)
    if args.throughput is not None:
        return _throughput(trainer, args)
    model_dir = trainer.fit(resume=args.resume, init_from=args.init_from)
    print(f"model written to {model_dir}")
    return 0


def _throughput(trainer: Trainer, args: argparse.Namespace) -> int:
    """`--throughput STEPS`: print seconds per step by part (and the top operators with --profile)."""
    import torch

    from olsd_ros.config import ConfigError
    from olsd_ros.train.throughput import measure

    if args.throughput < 1 or args.resume:
        raise ConfigError("--throughput takes a number of steps >= 1 and no --resume (it trains nothing to disk)")
    if args.init_from:
        trainer.load_init(args.init_from)
    result = measure(trainer, args.throughput, profile_rows=args.profile)
    cfg = trainer.cfg
    print(f"{args.stage} {args.config}: batch {cfg.train.batch_size}, {torch.get_num_threads()} thread(s), "
          f"device {trainer.device}")
    print("\n".join(result.lines()))
    if result.profile:
        print(result.profile)
    return 0

