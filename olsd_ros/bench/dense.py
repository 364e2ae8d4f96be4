"""The sparse-vs-dense comparison: the shipped graph U-Net against a dense-voxel U-Net of the same widths.

`DenseLatentUNet` is the dense counterpart of `olsd_ros.latent.unet.LatentUNet`: the same levels, channel
widths, blocks per level, group norms and timestep FiLM, with 3x3x3 convs over a dense latent grid
[B, C, cx, cy, cz] instead of graph convs over the octree's dual graph (level i = grid of depth 5 - i, halved per
axis: 32x32x16, then 16x16x8), stride-2 convs for the 8-sibling down/upsampling. `sparse_vs_dense` times one
denoising step and measures its peak memory for both on the same structures. The dense net is untrained:
weights do not change the time or memory of a forward pass, only its output.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import gc
import math
import resource
import statistics
import time
import warnings
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, TypeVar

import torch
import torch.nn.functional as F
from torch import nn

from olsd_ros.latent.config import LatentConfig
from olsd_ros.latent.graphs import LATENT_DEPTH, graphs_to, latent_graphs, scene_counts, unet_graphs
from olsd_ros.nn.conv3d import Conv3d
from olsd_ros.nn.embedding import timestep_embedding
from olsd_ros.octree.graphs import OctreeGraphs

if TYPE_CHECKING:
    from olsd_ros.pipeline import CompletionPipeline

T = TypeVar("T")
MIB = 2.0**20
STEP_T = 500  # the timestep of the timed denoising step (cost does not depend on it)


class DenseResBlock(nn.Module):
    """norm -> SiLU -> conv -> norm -> FiLM(emb) -> SiLU -> dropout -> conv (zero-init), plus a (1x1x1) skip.

    Forward: x [B, in_c, X, Y, Z], emb [B, emb_dim] -> [B, out_c, X, Y, Z].
    """

    def __init__(self, in_c: int, out_c: int, emb_dim: int, groups: int, dropout: float, kernel: int) -> None:
        super().__init__()
        self.norm1 = nn.GroupNorm(math.gcd(groups, in_c), in_c)
        self.conv1 = Conv3d(in_c, out_c, kernel, padding=kernel // 2, bias=False)
        self.norm2 = nn.GroupNorm(math.gcd(groups, out_c), out_c)
        self.emb = nn.Sequential(nn.SiLU(), nn.Linear(emb_dim, 2 * out_c))
        self.dropout = nn.Dropout(dropout)
        self.conv2 = Conv3d(out_c, out_c, kernel, padding=kernel // 2, bias=False)
        nn.init.zeros_(self.conv2.weight)
        self.skip = nn.Identity() if in_c == out_c else Conv3d(in_c, out_c, 1)

    def forward(self, x: torch.Tensor, emb: torch.Tensor) -> torch.Tensor:
        scale, shift = self.emb(emb)[:, :, None, None, None].chunk(2, dim=1)
        h = self.norm2(self.conv1(F.silu(self.norm1(x))))
        h = self.conv2(self.dropout(F.silu(h * (1 + scale) + shift)))
        return self.skip(x) + h


def _blocks(n: int, in_c: int, out_c: int, emb_dim: int, groups: int, dropout: float, kernel: int) -> nn.ModuleList:
    return nn.ModuleList(DenseResBlock(in_c if i == 0 else out_c, out_c, emb_dim, groups, dropout, kernel)
                         for i in range(n))


class DenseLatentUNet(nn.Module):
    """forward(x_t [B, latent_dim, X, Y, Z], t [B]) -> [B, latent_dim, X, Y, Z]; each side divisible by
    2^(len(channels) - 1). Output zero-initialised, as LatentUNet's."""

    def __init__(self, latent_dim: int, channels: Sequence[int] = (64, 128), blocks_per_level: int = 1,
                 groups: int = 8, dropout: float = 0.0, kernel: int = 3) -> None:
        super().__init__()
        self.channels = list(channels)
        c0, emb_dim = self.channels[0], 4 * self.channels[0]
        args = (emb_dim, groups, dropout, kernel)
        self.time_mlp = nn.Sequential(nn.Linear(c0, emb_dim), nn.SiLU(), nn.Linear(emb_dim, emb_dim))
        self.conv_in = Conv3d(latent_dim, c0, kernel, padding=kernel // 2, bias=False)
        self.down, self.downsample, self.up, self.upsample = (nn.ModuleList() for _ in range(4))
        for i, ch in enumerate(self.channels):
            self.down.append(_blocks(blocks_per_level, ch, ch, *args))
            if i + 1 < len(self.channels):
                self.downsample.append(Conv3d(ch, self.channels[i + 1], 2, stride=2))
        self.mid = _blocks(1, self.channels[-1], self.channels[-1], *args)
        for i in reversed(range(len(self.channels))):
            self.up.append(_blocks(blocks_per_level, 2 * self.channels[i], self.channels[i], *args))
            if i > 0:
                self.upsample.append(nn.ConvTranspose3d(self.channels[i], self.channels[i - 1], 2, stride=2))
        self.norm_out = nn.GroupNorm(math.gcd(groups, c0), c0)
        self.conv_out = Conv3d(c0, latent_dim, 1)
        nn.init.zeros_(self.conv_out.weight)
        nn.init.zeros_(self.conv_out.bias)

    @classmethod
    def like(cls, config: LatentConfig, kernel: int = 3) -> DenseLatentUNet:
        """The dense counterpart of the LatentUNet that `config` builds (same widths, blocks, groups)."""
        return cls(config.latent_dim, config.channels, config.blocks_per_level, config.groups, config.dropout, kernel)

    def forward(self, x: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        emb = self.time_mlp(timestep_embedding(t, self.channels[0]).to(x.dtype))
        h, skips = self.conv_in(x), []
        for i, blocks in enumerate(self.down):
            for block in blocks:
                h = block(h, emb)
            skips.append(h)
            if i < len(self.downsample):
                h = self.downsample[i](h)
        for block in self.mid:
            h = block(h, emb)
        for j, blocks in enumerate(self.up):
            h = torch.cat([h, skips.pop()], dim=1)
            for block in blocks:
                h = block(h, emb)
            if j < len(self.upsample):
                h = self.upsample[j](h)
        return self.conv_out(F.silu(self.norm_out(h)))


# ---- measuring ---------------------------------------------------------------------------------------------
def _status_kib(field: str) -> int:
    """A `VmXxx:  N kB` field of /proc/self/status."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise OSError(f"/proc/self/status has no {field}")


def _trim_heap() -> None:
    """Hand free malloc pages back to the kernel (glibc malloc_trim), so memory that a step reuses from an
    earlier call's freed heap is faulted in again and counted; no-op without glibc."""
    name = ctypes.util.find_library("c")
    libc = ctypes.CDLL(name) if name else None
    if libc is not None and hasattr(libc, "malloc_trim"):
        libc.malloc_trim(0)


def _reset_peak_rss() -> int:
    """Reset the kernel's peak RSS (VmHWM) to the current RSS (Linux >= 4.0); returns that RSS in KiB."""
    _trim_heap()
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    return _status_kib("VmRSS")


def memory_method(device: torch.device | str = "cpu") -> str:
    """How `peak_rss_during` measures on `device` here."""
    if torch.device(device).type == "cuda":
        return "torch.cuda.max_memory_allocated"
    try:
        _reset_peak_rss()
    except OSError:
        return "getrusage ru_maxrss (lower bound: no reset)"
    return "/proc/self VmHWM after clear_refs 5"


def peak_rss_during(fn: Callable[[], T], device: torch.device | str = "cpu") -> tuple[T, float]:
    """(fn(), peak memory growth in MiB while fn ran).

    CPU: peak resident set minus the resident set before, from VmHWM after trimming the malloc heap and
    resetting VmHWM by writing 5 to /proc/self/clear_refs (Linux >= 4.0). Where that is unavailable, the growth
    of getrusage's ru_maxrss, a lower bound (0 unless fn exceeds the process's earlier peak), with a warning.
    CUDA: peak allocated by torch's caching allocator (torch.cuda.reset_peak_memory_stats /
    max_memory_allocated) over the allocated bytes before.
    """
    gc.collect()
    if torch.device(device).type == "cuda":
        torch.cuda.synchronize(device)
        before = torch.cuda.memory_allocated(device)
        torch.cuda.reset_peak_memory_stats(device)
        result = fn()
        torch.cuda.synchronize(device)
        return result, (torch.cuda.max_memory_allocated(device) - before) / MIB
    try:
        before = _reset_peak_rss()
    except OSError:
        warnings.warn("peak RSS cannot be reset (no /proc/self/clear_refs, Linux < 4.0?): reporting the growth of "
                      "ru_maxrss, a lower bound", RuntimeWarning, stacklevel=2)
        start = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        result = fn()
        return result, (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - start) / 1024.0
    result = fn()
    return result, max(_status_kib("VmHWM") - before, 0) / 1024.0


def _sync(device: torch.device) -> None:
    if device.type == "cuda":
        torch.cuda.synchronize(device)


def median_ms(fn: Callable[[], Any], repeats: int, device: torch.device) -> float:
    """Median wall time (ms) of `repeats` calls of fn (device synchronised)."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        _sync(device)
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def _params(module: nn.Module) -> int:
    return sum(p.numel() for p in module.parameters())


def _summary(values: Sequence[float]) -> dict[str, float]:
    return {"mean": float(statistics.mean(values)), "min": float(min(values)), "max": float(max(values))}


# ---- the comparison ----------------------------------------------------------------------------------------
@torch.no_grad()
def _sparse_scene(pipeline: CompletionPipeline, split: torch.Tensor, repeats: int) -> dict[str, float]:
    """One scene's sparse step: rows per level, setup peak (graphs + first step), step ms and peak MiB.

    Graphs are built outside inference mode (their cached mean operators need version counters), the steps run
    inside it, as in `LatentModel.generate`."""
    unet, dev, cfg = pipeline.latent.unet, pipeline.device, pipeline.vae.cfg
    t = torch.full((1,), STEP_T, device=dev)

    def step(graphs: OctreeGraphs, x: torch.Tensor) -> torch.Tensor:
        with torch.inference_mode():
            return unet(x, t, graphs)

    def setup() -> tuple[OctreeGraphs, torch.Tensor]:
        graphs = unet_graphs(graphs_to(latent_graphs(split, cfg.full_depth, cfg.cross_depth), dev), unet.lowest_depth)
        x = torch.randn(scene_counts(graphs)[0], pipeline.latent.config.latent_dim, device=dev)
        step(graphs, x)  # builds and caches the graphs' mean operators, as the first sampling step does
        return graphs, x

    (graphs, x), setup_mib = peak_rss_during(setup, dev)
    _, peak = peak_rss_during(lambda: step(graphs, x), dev)
    rows = {d: graphs.graphs[d].num_nodes for d in range(unet.lowest_depth, LATENT_DEPTH + 1)}
    feature = sum(rows[LATENT_DEPTH - i] * c for i, c in enumerate(unet.channels)) * 4 / MIB
    return {"rows": rows, "setup_mib": setup_mib, "step_ms": median_ms(lambda: step(graphs, x), repeats, dev),
            "peak_mib": peak, "feature_mib": feature, "latent_mib": x.numel() * 4 / MIB}


@torch.inference_mode()
def _dense_grid(model: DenseLatentUNet, grid: tuple[int, int, int], latent_dim: int, repeats: int,
                device: torch.device) -> dict[str, Any]:
    """The dense step on one latent grid [1, latent_dim, *grid]: cells per level, step ms, peak MiB."""
    x = torch.randn(1, latent_dim, *grid, device=device)
    t = torch.full((1,), STEP_T, device=device)
    model(x, t)  # warm-up (kernel selection, allocator)
    _, peak = peak_rss_during(lambda: model(x, t), device)
    cells = [math.prod(grid) >> (3 * i) for i in range(len(model.channels))]
    return {"grid": list(grid), "cells": cells, "step_ms": median_ms(lambda: model(x, t), repeats, device),
            "peak_mib": peak, "feature_mib": sum(n * c for n, c in zip(cells, model.channels, strict=True)) * 4 / MIB,
            "latent_mib": x.numel() * 4 / MIB}


@torch.no_grad()
def _fine_nodes(pipeline: CompletionPipeline, grids: torch.Tensor) -> list[int]:
    """Rows per scene of the depth-6 dual graph of each grid's own patch octree (the VAE's finest graph)."""
    vae = pipeline.vae
    out = []
    for g in grids:
        graphs = vae.graphs_for(vae.patch_octree(g[None].to(pipeline.device)))
        out.append(graphs.graphs[6].num_nodes)
    return out


def sparse_vs_dense(pipeline: CompletionPipeline, splits: torch.Tensor, repeats: int = 5,
                    grids: torch.Tensor | None = None) -> dict[str, Any]:
    """One denoising step of the shipped sparse LatentUNet on latent_graphs(split) of each structure bool
    [B, 32, 32, 16] (one scene at a time) vs an untrained DenseLatentUNet of the same widths on the dense latent
    grid at the same resolution and at 2x (the depth-6 grid 64x64x32, dense only).

    grids uint8 [B, X, Y, Z] (those structures' scenes), if given, add the rows of the sparse depth-6 graph.
    Times are medians over `repeats` (ms); memory is `peak_rss_during` (MiB, growth during the step); feature_mib
    is one float32 feature map per U-Net level (rows or cells x channels x 4 B), latent_mib the float32 latents
    (rows or cells x latent_dim x 4 B; at depth 6 for the sparse graph: an estimate, no sparse net runs there).
    Returns a JSON-able dict.
    """
    dev, config = pipeline.device, pipeline.latent.config
    scenes = [_sparse_scene(pipeline, s[None], repeats) for s in splits.bool()]
    rows = {d: [s["rows"][d] for s in scenes] for d in scenes[0]["rows"]}
    dense = DenseLatentUNet.like(config).to(dev).eval()
    coarse = tuple(int(s) for s in splits.shape[1:])
    fine = tuple(2 * s for s in coarse)
    result = {
        "device": str(dev), "threads": torch.get_num_threads(), "repeats": repeats, "scenes": len(scenes),
        "memory_method": memory_method(dev),
        "note": "dense U-Net untrained: weights do not change the time or memory of a step",
        "sparse": {"rows": {str(d): _summary(r) for d, r in rows.items()},
                   "params": _params(pipeline.latent.unet),
                   **{k: statistics.median(s[k] for s in scenes) for k in
                      ("step_ms", "peak_mib", "setup_mib", "feature_mib", "latent_mib")}},
        "dense": {"params": _params(dense), **_dense_grid(dense, coarse, config.latent_dim, repeats, dev)},
        "dense_2x": _dense_grid(dense, fine, config.latent_dim, repeats, dev),
    }
    if grids is not None:
        fine_rows = _fine_nodes(pipeline, grids)
        result["dense_2x"]["sparse_rows_d6"] = _summary(fine_rows)
        result["dense_2x"]["sparse_latent_mib_d6"] = statistics.median(fine_rows) * config.latent_dim * 4 / MIB
    return result
