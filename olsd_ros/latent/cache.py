"""The latent cache: every ground-truth frame encoded once by a trained VAE (posterior mean).

Layout of a cache directory:
    <seq>/<frame:06d>.safetensors   split: bool [32, 32, 16], the depth-5 non-empty flags (stage 1's split grid);
                                    latent: float32 [N5, C], the VAE latents of the depth-5 dual graph of that
                                    split grid, in canonical order (`olsd_ros.latent.graphs`); metadata: vae_sha256
    index.yaml                      vae_sha256, spec, latent_dim, frames [{sequence, frame, nodes}], stats
Stats are over every cached value: `mean` per channel [C], and `std`, one global scalar: the std of the
per-channel-centred values. Diffusion works on (z - mean) / std, so every value has unit variance overall.
Writes are atomic and frames already cached (with the same VAE) are skipped, so a killed build resumes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch
import yaml
from safetensors import safe_open
from safetensors.torch import load_file, save_file
from tqdm import tqdm

from olsd_ros.checkpoint import read_config
from olsd_ros.data.atomic import atomic_path, write_text
from olsd_ros.data.ssc_dataset import SemanticGridDataset
from olsd_ros.errors import OlsdError
from olsd_ros.latent.graphs import LATENT_DEPTH, canonical_order
from olsd_ros.spec import get_spec
from olsd_ros.vae.model import GraphVAE
from olsd_ros.vae.pretrained import load_vae

INDEX = "index.yaml"
CACHE_VERSION = 1


class CacheError(OlsdError):
    """A latent cache is missing, incomplete or made with another VAE."""


def vae_checksum(vae_dir: str | Path) -> str:
    """The sha256 of a VAE stage directory's weights, as recorded in its config.yaml."""
    return str(read_config(vae_dir)["weights"]["sha256"])


def frame_path(out_dir: Path, sequence: str, frame: int) -> Path:
    return out_dir / sequence / f"{frame:06d}.safetensors"


@torch.no_grad()
def encode_frame(vae: GraphVAE, grid: torch.Tensor, coarse: tuple[int, int, int]) -> dict[str, torch.Tensor]:
    """uint8 learning ids [X, Y, Z] -> {split bool [cx, cy, cz], latent float32 [N5, C] canonical, on CPU}."""
    posterior, graphs = vae.encode(grid[None])
    split = graphs.octree.dense(LATENT_DEPTH, shape=coarse)[0]
    latent = posterior.mean[canonical_order(graphs, LATENT_DEPTH)]
    return {"split": split.cpu(), "latent": latent.float().cpu().contiguous()}


def _cached_checksum(path: Path) -> str | None:
    """The vae_sha256 recorded in a cached frame, None if the file is unreadable."""
    try:
        with safe_open(str(path), "pt") as f:
            return (f.metadata() or {}).get("vae_sha256")
    except Exception:  # noqa: BLE001 - any unreadable file is re-encoded
        return None


def _check_index(out_dir: Path, checksum: str) -> None:
    index = out_dir / INDEX
    if index.is_file():
        old = yaml.safe_load(index.read_text()) or {}
        if old.get("vae_sha256") != checksum:
            raise CacheError(f"{index}: cache made with VAE {str(old.get('vae_sha256'))[:12]}..., not "
                             f"{checksum[:12]}...; use another cache directory or delete this one")


def latent_stats(paths: list[Path]) -> dict[str, Any]:
    """Per-channel mean and the global std of the centred values over the `latent` tables of `paths` (float64)."""
    count, total, square = 0, None, None
    for p in paths:
        z = load_file(str(p))["latent"].double()
        total = z.sum(0) if total is None else total + z.sum(0)
        square = z.square().sum(0) if square is None else square + z.square().sum(0)
        count += z.shape[0]
    mean = total / count
    var_c = (square / count - mean.square()).clamp(min=0.0)
    return {"mean": [float(v) for v in mean], "std": float(var_c.mean().sqrt()),
            "channel_std": [float(v) for v in var_c.sqrt()], "count": count}


def build_latent_cache(vae_dir: str | Path, data_root: str | Path, sequences: list[str], out_dir: str | Path,
                       device: str | torch.device = "cpu", progress: bool = True) -> dict[str, Any]:
    """Encode every ground-truth frame of `sequences` under data_root into out_dir; returns the index written.

    CacheError when out_dir holds latents of another VAE. The index lists every frame cached in out_dir.
    """
    out_dir, checksum = Path(out_dir), vae_checksum(vae_dir)
    config = read_config(vae_dir)
    spec = get_spec(config["spec"])
    _check_index(out_dir, checksum)
    dataset = SemanticGridDataset(data_root, sequences, spec, augment=False)
    todo = [i for i, f in enumerate(dataset.frames)
            if _cached_checksum(frame_path(out_dir, f.sequence, f.frame)) != checksum]
    if todo:
        vae = load_vae(vae_dir, device, spec.name)
        if vae.cfg.depth_stop != LATENT_DEPTH:
            raise CacheError(f"{vae_dir}: VAE latents at depth {vae.cfg.depth_stop}; latent diffusion needs "
                             f"depth_stop {LATENT_DEPTH}")
        for i in tqdm(todo, desc="latent cache", disable=not progress):
            f = dataset.frames[i]
            tensors = encode_frame(vae, dataset[i].to(device), spec.coarse)
            with atomic_path(frame_path(out_dir, f.sequence, f.frame)) as tmp:
                save_file(tensors, str(tmp), metadata={"vae_sha256": checksum})
    return write_index(out_dir, checksum, spec.name)


def write_index(out_dir: Path, checksum: str, spec: str) -> dict[str, Any]:
    """Scan out_dir's cached frames (all made with `checksum`) and write index.yaml with their stats."""
    paths = sorted(out_dir.glob("*/*.safetensors"))
    frames = []
    for p in paths:
        if _cached_checksum(p) != checksum:
            raise CacheError(f"{p}: not made with VAE {checksum[:12]}...; delete it or use another cache directory")
        with safe_open(str(p), "pt") as f:
            nodes, dim = f.get_slice("latent").get_shape()
        frames.append({"sequence": p.parent.name, "frame": int(p.stem), "nodes": int(nodes)})
    if not frames:
        raise CacheError(f"{out_dir}: no cached frames")
    index = {"version": CACHE_VERSION, "vae_sha256": checksum, "spec": spec, "latent_dim": int(dim),
             "frames": frames, "stats": latent_stats(paths)}
    write_text(out_dir / INDEX, yaml.safe_dump(index, sort_keys=False))
    return index


def read_index(cache_dir: str | Path, vae_sha256: str | None = None) -> dict[str, Any]:
    """index.yaml of a cache; CacheError if missing or (with vae_sha256) made with another VAE."""
    path = Path(cache_dir) / INDEX
    if not path.is_file():
        raise CacheError(f"{path}: missing; build the cache first (data.vae + data.root in the latent config)")
    index = yaml.safe_load(path.read_text()) or {}
    if index.get("version") != CACHE_VERSION:
        raise CacheError(f"{path}: cache version {index.get('version')}, expected {CACHE_VERSION}")
    if vae_sha256 is not None and index.get("vae_sha256") != vae_sha256:
        raise CacheError(f"{path}: cache made with VAE {str(index.get('vae_sha256'))[:12]}..., "
                         f"expected {vae_sha256[:12]}...")
    return index
