"""Training data of the latent diffusion: cached frames and their batching onto one batched dual graph."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import torch
from safetensors.torch import load_file
from torch.utils.data import Dataset

from olsd_ros.latent.cache import CacheError, frame_path, read_index
from olsd_ros.latent.graphs import graphs_to, latent_graphs, place_scenes
from olsd_ros.vae.graphs import OctreeGraphs


@dataclass(frozen=True)
class LatentBatch:
    """graphs: the batched graphs of depths full..5 of B split grids; x0: float32 [N5, C] scaled latents."""

    graphs: OctreeGraphs
    x0: torch.Tensor

    def to(self, device: torch.device | str) -> LatentBatch:
        return LatentBatch(graphs_to(self.graphs, device), self.x0.to(device))


class LatentCacheDataset(Dataset):
    """Cached frames of `sequences`: items {split bool [32, 32, 16], latent float32 [N5, C] (VAE units)}.

    Indexed by virtual index (item v % len, see olsd_ros.train.sampler). CacheError on a missing frame or a
    cache of another VAE (when vae_sha256 is given).
    """

    def __init__(self, cache_dir: str | Path, sequences: list[str], vae_sha256: str | None = None) -> None:
        self.cache_dir = Path(cache_dir)
        self.index = read_index(cache_dir, vae_sha256)
        wanted = set(sequences)
        self.frames = [(f["sequence"], int(f["frame"])) for f in self.index["frames"] if f["sequence"] in wanted]
        if not self.frames:
            raise CacheError(f"{self.cache_dir}: no cached frames of sequences {sorted(wanted)}")

    def __len__(self) -> int:
        return len(self.frames)

    def __getitem__(self, v: int) -> dict[str, torch.Tensor]:
        return load_file(str(frame_path(self.cache_dir, *self.frames[v % len(self.frames)])))


def collate_latents(items: list[dict[str, torch.Tensor]], mean: torch.Tensor, std: float, full_depth: int = 3,
                    cross_depth: bool = True) -> LatentBatch:
    """One batched graph of the items' split grids, with each scene's latents (z - mean) / std at its rows.

    mean: float32 [C]. Rows are matched by (batch, depth, Morton key) through the canonical order.
    """
    graphs = latent_graphs(torch.stack([it["split"] for it in items]), full_depth, cross_depth)
    x0 = place_scenes(graphs, [(it["latent"] - mean) / std for it in items])
    return LatentBatch(graphs, x0)
