"""Generation quality: MMD and KID between per-scene features of generated and held-out scenes.

The feature of a scene (`scene_features`) is built from the shipped VAE: the scene is encoded on its own
ground-truth structure (the patch octree of its non-empty patches), and the posterior means of the depth-5
dual-graph rows (the latents stage 2 diffuses, leaves of depths 3-4 included) are pooled per latent channel
(mean, std); the normalised class histogram of its occupied voxels and its occupied share are appended.
Features of every set are standardised per dimension by the reference set's mean / std before scoring, so no
single unit dominates the kernels; the std is floored at MIN_STD, so a dimension nearly constant over a small
reference set (a class holding ~1% of every scene) does not blow up KID's cubic kernel. Few scenes make both
estimates noisy; `score_scenes` therefore also scores a second real set against the reference (the floor a
perfect generator would reach).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import torch
from tqdm import tqdm

from olsd_ros.taxonomy import IGNORE
from olsd_ros.vae.model import GraphVAE

if TYPE_CHECKING:
    from olsd_ros.pipeline import CompletionPipeline

LATENT_DEPTH = 5
MIN_STD = 0.01  # floor of a dimension's scale: 1% of a class share (latent channel stds here are ~0.01-0.1)
FEATURE = ("VAE posterior mean on the scene's own structure, depth-5 graph rows: per-channel mean and std; "
           "class histogram of occupied voxels (classes 1..C-1); occupied share")


def _latent_stats(vae: GraphVAE, grids: torch.Tensor) -> torch.Tensor:
    """float64 [B, 2 * latent_dim]: per-scene channel mean and std of the depth-5 posterior means."""
    posterior, graphs = vae.encode(grids)
    batch = graphs.graphs[LATENT_DEPTH].batch
    z = posterior.mean.double()
    b = grids.shape[0]
    count = torch.bincount(batch, minlength=b).clamp_min(1).double()[:, None]
    mean = z.new_zeros(b, z.shape[1]).index_add_(0, batch, z) / count
    var = z.new_zeros(b, z.shape[1]).index_add_(0, batch, (z - mean[batch]).square()) / count
    return torch.cat([mean, var.sqrt()], dim=1)


def _class_stats(grids: torch.Tensor, num_classes: int) -> torch.Tensor:
    """float64 [B, num_classes]: histogram of classes 1..C-1 over occupied voxels (sums to 1; 0 if none), share."""
    flat = grids.reshape(grids.shape[0], -1).long()
    occupied = (flat > 0) & (flat != IGNORE)
    counts = torch.stack([torch.bincount(f[o], minlength=num_classes)[1:num_classes] for f, o in zip(flat, occupied,
                                                                                                    strict=True)])
    total = occupied.sum(1, keepdim=True)
    hist = counts.double() / total.clamp_min(1).double()
    return torch.cat([hist, total.double() / flat.shape[1]], dim=1)


@torch.no_grad()
def scene_features(vae: GraphVAE, grids: torch.Tensor, batch_size: int = 4) -> np.ndarray:
    """float64 [B, 2 * latent_dim + num_classes] features (module doc) of grids uint8 [B, X, Y, Z] learning ids.

    Scenes are encoded `batch_size` at a time; the VAE's norms are per scene, so batching does not change them.
    """
    device = next(vae.parameters()).device
    out = []
    for chunk in grids.split(batch_size):
        chunk = chunk.to(device)
        out.append(torch.cat([_latent_stats(vae, chunk), _class_stats(chunk, vae.cfg.num_classes)], dim=1).cpu())
    return torch.cat(out).numpy()


def standardise(x: np.ndarray, reference: np.ndarray, min_std: float = MIN_STD) -> np.ndarray:
    """x [N, F] minus reference [R, F]'s mean, over its std per dimension (at least min_std)."""
    return (x - reference.mean(0)) / np.maximum(reference.std(0), min_std)


def _sq_dists(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.maximum((a * a).sum(1)[:, None] + (b * b).sum(1)[None] - 2.0 * a @ b.T, 0.0)


def _unbiased_mmd2(kxx: np.ndarray, kyy: np.ndarray, kxy: np.ndarray) -> float:
    """Unbiased MMD^2 from the kernel matrices (diagonals of kxx, kyy left out); needs >= 2 rows each."""
    m, n = kxx.shape[0], kyy.shape[0]
    if m < 2 or n < 2:
        raise ValueError(f"MMD needs at least 2 samples per set, got {m} and {n}")
    xx = (kxx.sum() - np.trace(kxx)) / (m * (m - 1))
    yy = (kyy.sum() - np.trace(kyy)) / (n * (n - 1))
    return float(xx + yy - 2.0 * kxy.mean())


def mmd_rbf(x: np.ndarray, y: np.ndarray) -> float:
    """Unbiased MMD^2 of x [M, F] and y [N, F], kernel exp(-|a-b|^2 / (2 s^2)), s = the median pairwise distance
    of the pooled set (distinct pairs). Symmetric in x, y; ~0 (may be slightly negative) for one distribution."""
    pooled = np.concatenate([x, y])
    d2 = _sq_dists(pooled, pooled)
    off = d2[~np.eye(len(pooled), dtype=bool)]
    s2 = float(np.median(off)) if off.size else 1.0
    k = np.exp(-d2 / (2.0 * (s2 if s2 > 0 else 1.0)))
    m = len(x)
    return _unbiased_mmd2(k[:m, :m], k[m:, m:], k[:m, m:])


def _poly_mmd2(x: np.ndarray, y: np.ndarray) -> float:
    d = x.shape[1]
    return _unbiased_mmd2((x @ x.T / d + 1.0) ** 3, (y @ y.T / d + 1.0) ** 3, (x @ y.T / d + 1.0) ** 3)


def kid(x: np.ndarray, y: np.ndarray, num_subsets: int = 100, subset_size: int = 1000,
        seed: int = 0) -> tuple[float, float | None]:
    """KID (Binkowski et al. 2018): mean and std over `num_subsets` random subsets (without replacement, of
    min(subset_size, M, N) rows from each set) of the unbiased MMD^2 with k(a, b) = (a.b / F + 1)^3. The std is
    None where both sets are no larger than a subset: every subset is then the whole set and shows no spread."""
    size = min(subset_size, len(x), len(y))
    rng = np.random.default_rng(seed)
    values = [_poly_mmd2(x[rng.choice(len(x), size, replace=False)], y[rng.choice(len(y), size, replace=False)])
              for _ in range(num_subsets)]
    whole = size == len(x) == len(y)
    return float(np.mean(values)), None if whole else float(np.std(values))


def _scores(features: np.ndarray, reference: np.ndarray, kid_subsets: int, seed: int) -> dict[str, float | None]:
    x, y = standardise(features, reference), standardise(reference, reference)
    kid_mean, kid_std = kid(x, y, kid_subsets, seed=seed)
    return {"mmd": mmd_rbf(x, y), "kid_mean": kid_mean, "kid_std": kid_std, "samples": len(features)}


def generate_scenes(pipeline: CompletionPipeline, samples: int, structure_steps: int, latent_steps: int, seed: int,
                    progress: bool = False,
                    structures: np.ndarray | None = None) -> tuple[np.ndarray, list[dict[str, float]]]:
    """uint8 [samples, X, Y, Z] unconditional scenes (seeds seed, seed + 1, ...) and their stage timings (ms);
    structures bool [samples, cx, cy, cz]: stage 2 fills these coarse structures instead of stage 1's."""
    grids, timings = [], []
    for i in tqdm(range(samples), desc="generate", disable=not progress):
        given = None if structures is None else structures[i]
        c = pipeline.generate(seed + i, structure_steps, latent_steps, structure=given)
        grids.append(c.grid)
        timings.append(c.timings_ms)
    return np.stack(grids), timings


def _column_share(grids: np.ndarray, voxel_size: float, from_m: float, to_m: float | None) -> float:
    """Mean over grids uint8 [N, X, Y, Z] of the share of (x, y) columns with an occupied voxel between `from_m`
    and `to_m` metres (None: the top) above each scene's lowest occupied layer (0 for an empty scene)."""
    occupied = (grids != 0) & (grids != IGNORE)
    shares = []
    for occ in occupied:
        layers = np.flatnonzero(occ.any(axis=(0, 1)))
        if not layers.size:
            shares.append(0.0)
            continue
        lo = layers[0] + round(from_m / voxel_size)
        hi = None if to_m is None else layers[0] + max(1, round(to_m / voxel_size))
        shares.append(float(occ[:, :, lo:hi].any(axis=2).mean()))
    return float(np.mean(shares))


def ground_coverage(grids: np.ndarray, voxel_size: float, height_m: float = 1.0) -> float:
    """Share of (x, y) columns of grids uint8 [N, X, Y, Z] with an occupied voxel in the lowest `height_m` metres
    above each scene's lowest occupied layer (a street or a room has a floor almost everywhere)."""
    return _column_share(grids, voxel_size, 0.0, height_m)


def upright_coverage(grids: np.ndarray, voxel_size: float, above_m: float = 2.0) -> float:
    """Share of (x, y) columns of grids uint8 [N, X, Y, Z] with an occupied voxel `above_m` metres or more above
    each scene's lowest occupied layer: what stands up (walls, crowns, poles; not cars or the ground)."""
    return _column_share(grids, voxel_size, above_m, None)


def class_shares(grids: np.ndarray, num_classes: int) -> np.ndarray:
    """float64 [C-1]: share of each class 1..C-1 among the occupied voxels of grids uint8 [N, X, Y, Z]."""
    labels = grids[(grids != 0) & (grids != IGNORE)].astype(np.int64)
    counts = np.bincount(labels, minlength=num_classes)[1:num_classes].astype(np.float64)
    return counts / max(counts.sum(), 1.0)


def readable_stats(generated: np.ndarray, reference: np.ndarray, num_classes: int,
                   voxel_size: float) -> dict[str, float]:
    """Ground and upright coverage of both sets and the total-variation distance of their class shares (0 = same
    mix)."""
    tv = 0.5 * float(np.abs(class_shares(generated, num_classes) - class_shares(reference, num_classes)).sum())
    return {"ground_coverage": ground_coverage(generated, voxel_size),
            "ground_coverage_reference": ground_coverage(reference, voxel_size),
            "upright_coverage": upright_coverage(generated, voxel_size),
            "upright_coverage_reference": upright_coverage(reference, voxel_size), "class_share_tv": tv}


def score_scenes(vae: GraphVAE, generated: np.ndarray, reference: np.ndarray, floor: np.ndarray | None = None,
                 kid_subsets: int = 100, seed: int = 0) -> dict[str, Any]:
    """MMD / KID of any method's scenes uint8 [M, X, Y, Z] vs reference [R, X, Y, Z] (learning ids) on the
    features of `vae`; floor [S, X, Y, Z] real scenes scored the same way (None: skipped).

    Returns {mmd, kid_mean, kid_std (None: see kid), samples, references, feature,
    floor: {mmd, kid_mean, kid_std, samples} | None}.
    """
    ref = scene_features(vae, torch.from_numpy(np.ascontiguousarray(reference)))
    gen = scene_features(vae, torch.from_numpy(np.ascontiguousarray(generated)))
    result = {**_scores(gen, ref, kid_subsets, seed), "references": len(ref), "feature": FEATURE, "floor": None}
    if floor is not None:
        real = scene_features(vae, torch.from_numpy(np.ascontiguousarray(floor)))
        result["floor"] = _scores(real, ref, kid_subsets, seed)
    return result


def generation_scores(pipeline: CompletionPipeline, reference: np.ndarray, samples: int = 8,
                      structure_steps: int = 10, latent_steps: int = 10, seed: int = 0, progress: bool = False,
                      floor: np.ndarray | None = None, kid_subsets: int = 100,
                      structures: np.ndarray | None = None) -> dict[str, Any]:
    """`score_scenes` of `samples` scenes generated by `pipeline` (DDIM steps per stage) on its own VAE, plus
    ms_per_scene (mean total), stage_ms (mean per stage), structure_steps (None where `structures`, bool
    [samples, cx, cy, cz], replaced stage 1: see generate_scenes) and latent_steps."""
    grids, timings = generate_scenes(pipeline, samples, structure_steps, latent_steps, seed, progress, structures)
    stage_ms = {k: float(np.mean([t[k] for t in timings])) for k in timings[0]}
    return {**score_scenes(pipeline.vae, grids, reference, floor, kid_subsets, seed),
            **readable_stats(grids, reference, pipeline.spec.num_classes, pipeline.spec.voxel_size),
            "ms_per_scene": stage_ms["total"], "stage_ms": stage_ms,
            "structure_steps": structure_steps if structures is None else None, "latent_steps": latent_steps}


def held_out_scenes(root: str, sequences: list[str] | tuple[str, ...], spec: Any,
                    limit: int | None = None) -> np.ndarray:
    """uint8 [N, X, Y, Z] learning-id ground-truth scenes of ROOT/sequences/SEQ/voxels (the first `limit`)."""
    from olsd_ros.data.ssc_dataset import SemanticGridDataset

    ds = SemanticGridDataset(root, list(sequences), spec, augment=False)
    n = len(ds) if limit is None else min(limit, len(ds))
    return np.stack([ds.load(i) for i in range(n)])
