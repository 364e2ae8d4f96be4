"""Generation MMD / KID of the shipped models vs held-out scenes, and one denoising step of the sparse graph
U-Net vs a dense-voxel U-Net of the same widths (time, memory). Prints tables; --json writes every figure.

    OMP_NUM_THREADS=1 .venv/bin/python scripts/bench_generation.py --models models/kitti \\
        --reference data/synth_kitti_val:00,01,02 --floor data/synth_kitti_train:05 --floor-scenes 8 \\
        --samples 8 --steps 10,10 --steps 5,5 --json runs/bench_generation.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np
import torch

from olsd_ros.bench.dense import sparse_vs_dense
from olsd_ros.bench.generation import generation_scores, held_out_scenes
from olsd_ros.bench.report import dense_table
from olsd_ros.grid import voxelize as vz
from olsd_ros.pipeline import CompletionPipeline
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE


def load_scenes(where: str, spec: SceneSpec, limit: int | None = None) -> np.ndarray:
    """uint8 [N, X, Y, Z] ground-truth scenes of 'ROOT:SEQ,SEQ' (all frames, or the first `limit`)."""
    root, seqs = where.rsplit(":", 1)
    return held_out_scenes(root, seqs.split(","), spec, limit)


def steps_pair(text: str) -> tuple[int, int]:
    s, z = text.split(",")
    return int(s), int(z)


def generation_table(runs: list[dict[str, Any]]) -> str:
    rows = ["| steps (structure+latent) | set | n | MMD^2 (rbf) | KID (mean +- std) | ms / scene |",
            "| --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        steps = f"{r['structure_steps']}+{r['latent_steps']}"
        rows.append(f"| {steps} | generated | {r['samples']} | {r['mmd']:.4f} | {r['kid_mean']:.4f} +- "
                    f"{r['kid_std']:.4f} | {r['ms_per_scene']:.0f} |")
        if r["floor"] is not None:
            f = r["floor"]
            rows.append(f"| - | real floor | {f['samples']} | {f['mmd']:.4f} | {f['kid_mean']:.4f} +- "
                        f"{f['kid_std']:.4f} | - |")
    return "\n".join(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--models", default="models/kitti")
    ap.add_argument("--reference", default="data/synth_kitti_val:00,01,02", help="ROOT:SEQ,SEQ held-out scenes")
    ap.add_argument("--floor", default="data/synth_kitti_train:05", help="ROOT:SEQ real scenes for the floor")
    ap.add_argument("--floor-scenes", type=int, default=8)
    ap.add_argument("--samples", type=int, default=8)
    ap.add_argument("--steps", type=steps_pair, action="append", help="STRUCTURE,LATENT DDIM steps (repeatable)")
    ap.add_argument("--repeats", type=int, default=5, help="timed denoising steps per net and scene")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    pipe = CompletionPipeline.from_pretrained(args.models, args.device)
    reference = load_scenes(args.reference, pipe.spec)
    floor = load_scenes(args.floor, pipe.spec, args.floor_scenes)
    runs = [generation_scores(pipe, reference, args.samples, s, z, args.seed, True, floor)
            for s, z in (args.steps or [(10, 10)])]
    print(generation_table(runs))
    splits = torch.from_numpy(np.stack([vz.coarse_occupancy((g > 0) & (g != IGNORE), pipe.spec) for g in reference]))
    dense = sparse_vs_dense(pipe, splits, args.repeats, torch.from_numpy(reference))
    print(f"\nsparse vs dense, one denoising step, {dense['scenes']} held-out structures, {dense['device']}, "
          f"{dense['threads']} thread(s), memory: {dense['memory_method']}; {dense['note']}")
    print(dense_table(dense))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"generation": runs, "sparse_vs_dense": dense}, indent=1))


if __name__ == "__main__":
    main()
