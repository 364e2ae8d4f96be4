"""Training data of the latent diffusion: cached frames and their batching onto one batched dual graph.

A conditional model also reads each frame's scan condition (`build_condition_cache`: the cell channels of
olsd_ros.latent.condition of the frame's scan, its hits labeled by a trained segmentation front end, the same
computation the pipeline runs online), one file per frame beside the latent cache's layout.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from safetensors import safe_open
from safetensors.torch import load_file, save_file
from torch.utils.data import Dataset
from tqdm import tqdm

from olsd_ros.checkpoint import read_config
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.atomic import atomic_path
from olsd_ros.data.ssc_dataset import list_voxel_frames, scan_path
from olsd_ros.grid import voxelize as vz
from olsd_ros.latent.cache import CacheError, frame_path, read_index
from olsd_ros.latent.condition import node_condition, scan_condition
from olsd_ros.latent.graphs import graphs_to, latent_graphs, place_scenes
from olsd_ros.octree.graphs import OctreeGraphs
from olsd_ros.segment.model import Segmenter
from olsd_ros.spec import SceneSpec


@dataclass(frozen=True)
class LatentBatch:
    """graphs: the batched graphs of depths full..5 of B split grids; x0: float32 [N5, C] scaled latents;
    cond: float32 [N5, K] the scans' node condition (None: unconditional data)."""

    graphs: OctreeGraphs
    x0: torch.Tensor
    cond: torch.Tensor | None = None

    def to(self, device: torch.device | str) -> LatentBatch:
        cond = None if self.cond is None else self.cond.to(device)
        return LatentBatch(graphs_to(self.graphs, device), self.x0.to(device), cond)


def _made_by(path: Path) -> tuple[str | None, str]:
    """(segmenter sha256, carving margin) a condition file was made with; (None, "") when unreadable."""
    try:
        with safe_open(str(path), "pt") as f:
            meta = f.metadata() or {}
    except Exception:  # noqa: BLE001 - any unreadable file is rebuilt
        return None, ""
    return meta.get("segment_sha256"), meta.get("carving_margin", "voxel")


def build_condition_cache(root: str | Path, sequences: list[str], out_dir: str | Path, spec: SceneSpec,
                          segment_dir: str | Path, device: torch.device | str = "cpu", max_range: float = 80.0,
                          progress: bool = True, margin: str = "voxel") -> Path:
    """Write `out_dir/<seq>/<frame>.safetensors` {cells float16 [K, cx, cy, cz]} for every ground-truth frame
    of `sequences` under root, from its scan carved with `margin` (grid.carving.MARGINS); frames already written
    with the same segmenter and margin are skipped."""
    out_dir, sha = Path(out_dir), str(read_config(segment_dir)["weights"]["sha256"])
    frames = [f for f in list_voxel_frames(root, sequences)
              if _made_by(frame_path(out_dir, f.sequence, f.frame)) != (sha, margin)]
    if frames:
        segmenter = Segmenter.from_pretrained(segment_dir, device, spec.name)
        for f in tqdm(frames, desc="scan conditions", disable=not progress):
            points = sk.read_scan(scan_path(f))[:, :3]
            points = points[np.isfinite(points).all(1) & (np.linalg.norm(points, axis=1) <= max_range)]
            labels = segmenter.label_hits(vz.occupancy(points, spec))
            cells = torch.from_numpy(scan_condition(points, labels, spec, max_range, margin=margin)).half()
            with atomic_path(frame_path(out_dir, f.sequence, f.frame)) as tmp:
                save_file({"cells": cells}, str(tmp), metadata={"segment_sha256": sha, "carving_margin": margin})
    return out_dir


class LatentCacheDataset(Dataset):
    """Cached frames of `sequences`: items {split bool [32, 32, 16], latent float32 [N5, C] (VAE units)}.

    Indexed by virtual index (item v % len, see olsd_ros.train.sampler). CacheError on a missing frame or a
    cache of another VAE (when vae_sha256 is given).
    """

    def __init__(self, cache_dir: str | Path, sequences: list[str], vae_sha256: str | None = None,
                 condition_dir: str | Path | None = None) -> None:
        self.cache_dir = Path(cache_dir)
        self.condition_dir = None if condition_dir is None else Path(condition_dir)
        self.index = read_index(cache_dir, vae_sha256)
        wanted = set(sequences)
        self.frames = [(f["sequence"], int(f["frame"])) for f in self.index["frames"] if f["sequence"] in wanted]
        if not self.frames:
            raise CacheError(f"{self.cache_dir}: no cached frames of sequences {sorted(wanted)}")

    def __len__(self) -> int:
        return len(self.frames)

    def __getitem__(self, v: int) -> dict[str, torch.Tensor]:
        frame = self.frames[v % len(self.frames)]
        item = load_file(str(frame_path(self.cache_dir, *frame)))
        if self.condition_dir is not None:
            path = frame_path(self.condition_dir, *frame)
            if not path.is_file():
                raise CacheError(f"{path}: no scan condition for frame {frame}; build the condition cache")
            item["cond"] = load_file(str(path))["cells"].float()
        return item


def collate_latents(items: list[dict[str, torch.Tensor]], mean: torch.Tensor, std: float, full_depth: int = 3,
                    cross_depth: bool = True) -> LatentBatch:
    """One batched graph of the items' split grids, with each scene's latents (z - mean) / std at its rows.

    mean: float32 [C]. Rows are matched by (batch, depth, Morton key) through the canonical order. Items with
    `cond` cells [K, cx, cy, cz] give the batch its node condition.
    """
    graphs = latent_graphs(torch.stack([it["split"] for it in items]), full_depth, cross_depth)
    x0 = place_scenes(graphs, [(it["latent"] - mean) / std for it in items])
    cond = node_condition(graphs, torch.stack([it["cond"] for it in items])) if "cond" in items[0] else None
    return LatentBatch(graphs, x0, cond)
