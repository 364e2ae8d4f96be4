#!/usr/bin/env python3
"""Octree and dual-graph size and build time for SemanticKITTI-like scenes (DESIGN section 7, memory).

For each scene: the patch occupancy (the scene grid reduced to patches by any()), its octree, the dual graph
of every depth (nodes, edges, build ms) and the bytes of a latent graph (N nodes x C float32) against a dense
patch grid of C floats per patch. Scenes come from `--occupancy-from SEQ_DIR`: ground-truth voxels/*.label when
the sequence has them, else its velodyne/*.bin scans voxelized; by default the first scan of the mini sequence.

    .venv/bin/python scripts/bench_graph.py [--occupancy-from SEQ_DIR] [--frames 3] [--channels 16] [--device cpu]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import torch

from olsd_ros.data.semantickitti import read_scan, read_voxel_labels
from olsd_ros.grid.voxelize import occupancy
from olsd_ros.octree import Octree, dual_graph
from olsd_ros.spec import KITTI, SceneSpec
from olsd_ros.taxonomy import IGNORE

DEFAULT_SEQ = Path("/work/shared/data/semantickitti_mini/sequences/00")


def scene_occupancies(seq: Path, spec: SceneSpec, frames: int) -> Iterator[tuple[str, np.ndarray]]:
    """(name, bool [X, Y, Z] scene occupancy): ground-truth labels if the sequence has them, else scans."""
    labels = sorted((seq / "voxels").glob("*.label"))[:frames]
    for path in labels:
        learning = spec.taxonomy.to_learning(read_voxel_labels(path, spec.grid), str(path))
        yield f"labels {path.name}", (learning != 0) & (learning != IGNORE)
    if not labels:
        for path in sorted((seq / "velodyne").glob("*.bin"))[:frames]:
            yield f"scan {path.name}", occupancy(read_scan(path), spec)


def patch_occupancy(occ: np.ndarray, spec: SceneSpec) -> np.ndarray:
    """bool patch grid [64, 64, 32]: a patch is occupied if any of its voxels is."""
    (px, py, pz), (gx, gy, gz) = spec.patch, spec.patch_grid
    return occ.reshape(gx, px, gy, py, gz, pz).any(axis=(1, 3, 5))


def timed_ms(fn: Callable[[], object], device: torch.device, repeats: int) -> tuple[float, object]:
    """Median wall time (ms) of `fn` over `repeats` runs after one warm-up, and its last result."""
    result, times = fn(), []
    for _ in range(repeats):
        if device.type == "cuda":
            torch.cuda.synchronize(device)
        start = time.perf_counter()
        result = fn()
        if device.type == "cuda":
            torch.cuda.synchronize(device)
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times), result


def report(name: str, patches: np.ndarray, spec: SceneSpec, channels: int, device: torch.device,
           repeats: int) -> None:
    occ = torch.from_numpy(patches)[None].to(device)
    depth, full = spec.octree_depth, spec.full_depth
    ms, octree = timed_ms(lambda: Octree.from_occupancy(occ, depth, full), device, repeats)
    dense_bytes = int(np.prod(spec.patch_grid)) * channels * 4
    print(f"\n{name}: {int(patches.sum())} / {patches.size} patches occupied; octree build {ms:.1f} ms")
    print("  octree nodes per depth: " + " ".join(f"{d}:{octree.num_nodes(d)}" for d in range(depth + 1)))
    print(f"  {'depth':>5} {'nodes':>7} {'leaves':>7} {'edges':>8} {'same-depth':>10} {'ms':>7} "
          f"{'latent C=' + str(channels):>12} {'vs dense':>8}")
    for d in range(full, depth + 1):
        ms, graph = timed_ms(lambda d=d: dual_graph(octree, d), device, repeats)
        same = dual_graph(octree, d, cross_depth=False).num_edges
        latent = graph.num_nodes * channels * 4
        print(f"  {d:>5} {graph.num_nodes:>7} {graph.num_leaves:>7} {graph.num_edges:>8} {same:>10} {ms:>7.1f} "
              f"{latent / 1024:>9.1f} KiB {latent / dense_bytes:>7.1%}")
    print(f"  dense {spec.patch_grid} x {channels} float32 grid: {dense_bytes / 1024:.1f} KiB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--occupancy-from", type=Path, default=DEFAULT_SEQ, metavar="SEQ_DIR",
                        help="a SemanticKITTI-format sequence folder (voxels/*.label, else velodyne/*.bin)")
    parser.add_argument("--frames", type=int, default=1, help="scenes to measure")
    parser.add_argument("--channels", type=int, default=16, help="latent channels C")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--repeats", type=int, default=5, help="timed runs per measurement (median)")
    args = parser.parse_args()
    device = torch.device(args.device)
    scenes = list(scene_occupancies(args.occupancy_from, KITTI, args.frames))
    if not scenes:
        raise SystemExit(f"{args.occupancy_from}: no voxels/*.label or velodyne/*.bin")
    print(f"device {device}, torch {torch.__version__}, {torch.get_num_threads()} threads")
    for name, occ in scenes:
        report(name, patch_occupancy(occ, KITTI), KITTI, args.channels, device, args.repeats)


if __name__ == "__main__":
    main()
