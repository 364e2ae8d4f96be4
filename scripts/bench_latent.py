#!/usr/bin/env python3
"""Latent-diffusion cost: graph U-Net parameters, forward ms and DDIM sampling ms (batch 1) per step count.

    .venv/bin/python scripts/bench_latent.py [--config olsd_ros/configs/latent_kitti.yaml] [--voxels FILE.bin ...]
                                             [--steps 10 20 50] [--repeats 3] [--threads 2] [--device cpu]

The graph is the depth-5 dual graph of the coarse occupancy (stage 1's split grid) of each SemanticKITTI voxel
file (default: semantickitti_mini 00/000000.bin). Weights are freshly initialised (timing does not depend on
them; the output layer is redrawn so the sampler does real work); latent_dim defaults to 16 (the kitti VAE's).
Prints the median and min of `--repeats` runs after one warm-up.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import torch

from olsd_ros.data.semantickitti import read_voxel_bits
from olsd_ros.grid.voxelize import coarse_occupancy
from olsd_ros.latent import LatentConfig, LatentModel, LatentScale, latent_graphs
from olsd_ros.spec import KITTI
from olsd_ros.train.config import load_config

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = ROOT / "olsd_ros" / "configs" / "latent_kitti.yaml"
DEFAULT_VOXELS = Path("/work/shared/data/semantickitti_mini/sequences/00/voxels/000000.bin")


def timings_ms(fn: Callable[[], object], repeats: int, device: torch.device) -> tuple[float, float]:
    """(median, min) wall time of fn() in ms after one warm-up call (synchronising CUDA); on a shared CPU the
    min is the figure least disturbed by other jobs."""
    def timed() -> float:
        t0 = time.perf_counter()
        fn()
        if device.type == "cuda":
            torch.cuda.synchronize(device)
        return (time.perf_counter() - t0) * 1000

    timed()
    runs = [timed() for _ in range(repeats)]
    return statistics.median(runs), min(runs)


def build_model(config_path: str, latent_dim: int, device: torch.device) -> LatentModel:
    model_cfg = dict(load_config(config_path).model)
    model_cfg.pop("eval", None)
    config = LatentConfig.from_dict({"latent_dim": latent_dim, **model_cfg})
    torch.manual_seed(0)
    unet = config.build_unet()
    torch.nn.init.normal_(unet.conv_out.weight, std=0.02)
    return LatentModel(unet, config, LatentScale((0.0,) * latent_dim, 1.0), None, device)


def bench_file(model: LatentModel, path: Path, steps: list[int], repeats: int, device: torch.device) -> None:
    t0 = time.perf_counter()
    split = torch.from_numpy(coarse_occupancy(read_voxel_bits(path, KITTI.grid), KITTI))
    graphs = latent_graphs(split[None], model.config.full_depth, model.config.cross_depth)
    graph_ms = (time.perf_counter() - t0) * 1000
    g = graphs.graphs[5]
    print(f"{path.name}: {int(split.sum())} occupied coarse cells, depth-5 graph {g.num_nodes} nodes "
          f"({g.num_leaves} coarse leaves), {g.num_edges} edges; depth-4 graph {graphs.graphs[4].num_nodes} nodes; "
          f"graphs built in {graph_ms:.0f} ms (CPU)")
    graphs_dev = model._graphs(graphs)
    x = torch.randn(g.num_nodes, model.config.latent_dim, device=device)
    t = torch.tensor([500], device=device)
    with torch.inference_mode():
        fwd, fwd_min = timings_ms(lambda: model.unet(x, t, graphs_dev), repeats, device)
    print(f"  forward: median {fwd:.1f} ms, min {fwd_min:.1f} ms")
    for n in steps:
        ms, ms_min = timings_ms(lambda n=n: model.generate(graphs, n, torch.Generator(device=device).manual_seed(0)),
                                repeats, device)
        print(f"  DDIM-{n}: median {ms:.0f} ms, min {ms_min:.0f} ms ({ms_min / n:.1f} ms/step at the min)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default=str(DEFAULT_CONFIG), help="a latent training config YAML")
    ap.add_argument("--voxels", type=Path, nargs="+", default=[DEFAULT_VOXELS], help="SemanticKITTI voxels/*.bin")
    ap.add_argument("--latent-dim", type=int, default=16)
    ap.add_argument("--steps", type=int, nargs="+", default=[10, 20, 50], help="DDIM step counts")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, default=None, help="torch CPU threads (default: torch's choice)")
    ap.add_argument("--device", default="cpu")
    args = ap.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    device = torch.device(args.device)
    model = build_model(args.config, args.latent_dim, device)
    c = model.config
    params = sum(p.numel() for p in model.unet.parameters())
    print(f"latent U-Net channels {list(c.channels)} x{c.blocks_per_level}, latent_dim {c.latent_dim}: "
          f"{params:,} parameters, device {device}, threads {torch.get_num_threads()}")
    for path in args.voxels:
        bench_file(model, path, args.steps, args.repeats, device)


if __name__ == "__main__":
    main()
