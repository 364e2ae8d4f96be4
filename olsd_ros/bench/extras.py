"""The benchmark's in-process measurements: generation MMD / KID and the sparse-vs-dense denoising step.

Both use the scene's shipped pipeline on the config's threads: generation at the steps of the scene's
`generation.steps` (0: the model dir's generation default), the denoising step at one step.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import torch

from olsd_ros.bench.config import BenchConfig
from olsd_ros.bench.dense import sparse_vs_dense as measure_sparse_vs_dense
from olsd_ros.bench.generation import FEATURE, generation_scores, held_out_scenes
from olsd_ros.grid import voxelize as vz
from olsd_ros.spec import get_spec


@functools.lru_cache(maxsize=2)
def _pipeline(models: str, scene: str, threads: int) -> Any:
    """The scene's shipped pipeline, loaded once for both measurements."""
    from olsd_ros.pipeline import CompletionPipeline

    torch.set_num_threads(threads)
    return CompletionPipeline.from_pretrained(models, spec_name=scene)


@functools.lru_cache(maxsize=2)
def _held_out(data: str, sequences: tuple[str, ...], scene: str) -> np.ndarray:
    return held_out_scenes(data, sequences, get_spec(scene))


def generation(cfg: BenchConfig, scene: str, progress: bool) -> dict[str, Any]:
    """MMD / KID of generated scenes at each of the scene's generation steps vs the held-out scenes; with a real
    floor, also the floor and stage 2 alone on the floor scenes' coarse structures."""
    s = cfg.scene(scene)
    pipe, reference = _pipeline(s.models, scene, cfg.threads), _held_out(s.data, s.sequences, scene)
    g = s.generation
    floor = None if g.floor_root is None else held_out_scenes(g.floor_root, g.floor_sequences, pipe.spec,
                                                              g.floor_count)
    out: dict[str, Any] = {"feature": FEATURE}
    for i, (structure_steps, latent_steps) in enumerate(g.steps):
        steps = (structure_steps or pipe.generation_steps[0], latent_steps or pipe.generation_steps[1])
        name = f"olsd {steps[0]} + {steps[1]} steps" + (" (default)" if steps == pipe.generation_steps else "")
        out[name] = generation_scores(pipe, reference, g.samples, *steps, cfg.seed, progress,
                                      floor if i == 0 else None)  # the floor does not depend on the steps
    if floor is not None:
        out["real floor"] = next(v for k, v in out.items() if k.startswith("olsd"))["floor"]
        # which stage limits generation: stage 2 and the decoder alone, on the floor scenes' own structures
        structures = np.stack([vz.grid_structure(f, pipe.spec) for f in floor])
        out["olsd stage 2 on the real floor's structures"] = generation_scores(
            pipe, reference, len(floor), 0, pipe.generation_steps[1], cfg.seed, progress, structures=structures)
    out["dense baseline"] = "not measured: no trained dense-voxel generator in the project"
    return out


def sparse_vs_dense(cfg: BenchConfig, scene: str) -> dict[str, Any]:
    """One denoising step, sparse graph U-Net vs a dense U-Net of the same widths, on the held-out structures."""
    s = cfg.scene(scene)
    pipe, grids = _pipeline(s.models, scene, cfg.threads), _held_out(s.data, s.sequences, scene)
    splits = np.stack([vz.grid_structure(g, pipe.spec) for g in grids])
    return measure_sparse_vs_dense(pipe, torch.from_numpy(splits), grids=torch.from_numpy(grids))
