"""The depth-5 dual-graph structure the latent diffusion runs on, and row bookkeeping across batches.

Latents live on the rows of the depth-5 dual graph (`LATENT_DEPTH`). A batched graph's rows are global over the
batch ([leaves of depth 3 of all scenes | leaves of depth 4 | all depth-5 nodes], see `olsd_ros.octree.dual_graph`),
so a scene's rows are not contiguous. The *canonical order* of a scene's rows is (depth, Morton key), which is the
row order of its own single-scene graph; `canonical_order` sorts any batched graph's rows by (batch, depth, key),
so per-scene latent tables stored in canonical order are placed into (and split out of) batched graphs exactly.
"""

from __future__ import annotations

from dataclasses import replace

import torch

from olsd_ros.octree import morton
from olsd_ros.octree.dual_graph import DualGraph
from olsd_ros.octree.graphs import OctreeGraphs
from olsd_ros.octree.octree import Octree

LATENT_DEPTH = 5


def latent_graphs(split_grid: torch.Tensor, full_depth: int = 3, cross_depth: bool = True) -> OctreeGraphs:
    """Graphs of depths full_depth..5 of coarse split grids bool [B, X, Y, Z] (or [X, Y, Z]), sides <= 32."""
    octree = Octree.from_occupancy(split_grid, LATENT_DEPTH, full_depth)
    return OctreeGraphs.build(octree, range(full_depth, LATENT_DEPTH + 1), cross_depth)


def unet_graphs(graphs: OctreeGraphs, lowest: int) -> OctreeGraphs:
    """`graphs` if it holds the graphs lowest..5 and their resampling maps, else those rebuilt from its octree."""
    needed = range(lowest, LATENT_DEPTH + 1)
    if all(d in graphs.graphs for d in needed) and all(d in graphs.resample for d in needed[1:]):
        return graphs
    if graphs.octree.depth < LATENT_DEPTH:
        raise ValueError(f"latent diffusion needs an octree of depth >= {LATENT_DEPTH}, got {graphs.octree.depth}")
    return OctreeGraphs.build(graphs.octree.truncated(LATENT_DEPTH), needed, graphs.cross_depth)


def node_keys(graphs: OctreeGraphs, depth: int = LATENT_DEPTH) -> torch.Tensor:
    """Morton keys int64 [N] (at each node's own depth) of the rows of graph `depth`."""
    g = graphs.graphs[depth]
    key = torch.empty_like(g.node_index)
    for e in range(g.full_depth, depth + 1):
        rows = g.node_depth == e
        key[rows] = graphs.octree.key[e][g.node_index[rows]]
    return key


def canonical_order(graphs: OctreeGraphs, depth: int = LATENT_DEPTH) -> torch.Tensor:
    """Rows int64 [N] of graph `depth` sorted by (batch, node depth, key): scene 0's canonical rows, then scene 1's."""
    g = graphs.graphs[depth]
    order_key = ((g.batch * (morton.MAX_DEPTH + 1) + g.node_depth) << (3 * morton.MAX_DEPTH)) | node_keys(graphs, depth)
    return torch.argsort(order_key)


def scene_counts(graphs: OctreeGraphs, depth: int = LATENT_DEPTH) -> list[int]:
    """Rows per scene of graph `depth`."""
    return torch.bincount(graphs.graphs[depth].batch, minlength=graphs.octree.batch_size).tolist()


def place_scenes(graphs: OctreeGraphs, scenes: list[torch.Tensor]) -> torch.Tensor:
    """[N, C] of the batched graph from per-scene tables [N_b, C] in canonical order (scene b = batch index b)."""
    counts = scene_counts(graphs)
    if [s.shape[0] for s in scenes] != counts:
        raise ValueError(f"per-scene rows {[s.shape[0] for s in scenes]} do not match the graph's {counts}")
    cat = torch.cat(scenes)
    out = cat.new_empty(cat.shape)
    out[canonical_order(graphs).to(cat.device)] = cat
    return out


def split_scenes(graphs: OctreeGraphs, x: torch.Tensor) -> list[torch.Tensor]:
    """The inverse of `place_scenes`: x [N, C] of the batched graph -> per-scene tables in canonical order."""
    return list(x[canonical_order(graphs).to(x.device)].split(scene_counts(graphs)))


def find_rows(graphs: OctreeGraphs, depth: torch.Tensor, batch: torch.Tensor, key: torch.Tensor) -> torch.Tensor:
    """Rows int64 [M] of the depth-5 graph holding the nodes (depth, batch, key) [M] each; -1 where absent.

    A node is absent when its level has no such cube or the cube is not a graph node (an inner node).
    """
    g, octree = graphs.graphs[LATENT_DEPTH], graphs.octree
    rows = torch.full_like(key, -1)
    for e in range(g.full_depth, LATENT_DEPTH + 1):
        sel = depth == e
        if not bool(sel.any()):
            continue
        level = octree.find(e, morton.batch_key(key[sel], batch[sel], e))
        in_graph = g.node_depth == e
        row_of = torch.full((octree.num_nodes(e),), -1, dtype=torch.int64, device=key.device)
        row_of[g.node_index[in_graph]] = torch.nonzero(in_graph).squeeze(1)
        rows[sel] = torch.where(level >= 0, row_of[level.clamp(min=0)], -1)
    return rows


def graphs_to(graphs: OctreeGraphs, device: torch.device | str) -> OctreeGraphs:
    """A copy of `graphs` (octree, dual graphs, resampling maps) on `device`."""
    def graph_to(g: DualGraph) -> DualGraph:
        return replace(g, edge_index=g.edge_index.to(device), edge_type=g.edge_type.to(device),
                       node_depth=g.node_depth.to(device), node_index=g.node_index.to(device),
                       batch=g.batch.to(device))

    return OctreeGraphs(graphs.octree.to(device), {d: graph_to(g) for d, g in graphs.graphs.items()},
                        {d: r.to(device) for d, r in graphs.resample.items()}, graphs.cross_depth)
