#!/usr/bin/env python3
"""Structure-diffusion cost: U-Net parameters, forward ms and DDIM sampling ms (batch 1) per step count.

    .venv/bin/python scripts/bench_structure.py [--config olsd_ros/configs/structure_kitti.yaml]
                                               [--steps 10 20 50] [--repeats 3] [--threads 2] [--device cpu]

The weights are freshly initialised (timing does not depend on them); the sampler is the one the model uses
(DDIM, eta 0, the config's spacing and clip). Prints medians of `--repeats` runs after one warm-up.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import torch

from olsd_ros.structure.config import StructureConfig
from olsd_ros.structure.model import StructureModel
from olsd_ros.train.config import load_config

DEFAULT_CONFIG = Path(__file__).resolve().parents[1] / "olsd_ros" / "configs" / "structure_kitti.yaml"


def median_ms(fn: Callable[[], object], repeats: int, device: torch.device) -> float:
    """Median wall time of fn() in ms after one warm-up call (synchronising CUDA)."""
    def timed() -> float:
        t0 = time.perf_counter()
        fn()
        if device.type == "cuda":
            torch.cuda.synchronize(device)
        return (time.perf_counter() - t0) * 1000

    timed()
    return statistics.median(timed() for _ in range(repeats))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default=str(DEFAULT_CONFIG), help="a structure training config YAML")
    ap.add_argument("--steps", type=int, nargs="+", default=[10, 20, 50], help="DDIM step counts")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, default=None, help="torch CPU threads (default: torch's choice)")
    ap.add_argument("--device", default="cpu")
    args = ap.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    device = torch.device(args.device)
    model_cfg = dict(load_config(args.config).model)
    model_cfg.pop("eval", None)
    config = StructureConfig.from_dict(model_cfg)
    torch.manual_seed(0)
    model = StructureModel(config.build_unet(), config, device)
    params = sum(p.numel() for p in model.unet.parameters())
    print(f"structure U-Net channels {list(config.channels)} x{config.blocks_per_level}: {params:,} parameters, "
          f"grid {list(config.coarse)}, device {device}, threads {torch.get_num_threads()}")
    x = torch.randn(1, *model.shape, device=device)
    t = torch.full((1,), 500, device=device)
    with torch.inference_mode():
        print(f"forward (batch 1): {median_ms(lambda: model.unet(x, t), args.repeats, device):.1f} ms")
    for steps in args.steps:
        ms = median_ms(lambda s=steps: model.generate(1, s, torch.Generator(device=device).manual_seed(0)),
                       args.repeats, device)
        print(f"DDIM {steps:3d} steps: {ms:.0f} ms ({ms / steps:.1f} ms/step)")


if __name__ == "__main__":
    main()
