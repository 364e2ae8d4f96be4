"""Known latents for completion: the labeled scan encoded by the VAE, anchored on the observed nodes of the
completed structure (the latent half of the paper's postconditioned blending).

A node of the target depth-5 graph (stage 1's structure) is known when the input's own depth-5 graph has the
same node (batch, depth, Morton key) and the input observed it:
- a depth-5 node holding input patches (a non-empty cell of the input) of which the scan saw (hit or carved) at
  least `min_seen` of the voxels, when a fine tri-state is given (a cell seen only in part is left to the
  diffusion to complete, rather than pinned to the sparse encoding of its few hits), or
- a leaf of depth full..4 (an empty region in both) whose coarse cells are all FREE in the optional tri-state
  coarse grid (cells outside the scene volume, z >= 16 of the 32^3 cube, are empty by construction: FREE).
Its reference is the input node's posterior mean (VAE units).
"""

from __future__ import annotations

import numpy as np
import torch

from olsd_ros.grid.carving import FREE, UNKNOWN
from olsd_ros.latent.graphs import LATENT_DEPTH, find_rows, node_keys
from olsd_ros.octree.graphs import OctreeGraphs
from olsd_ros.octree.octree import occupancy_pyramid
from olsd_ros.vae.model import GraphVAE


def free_pyramid(coarse_state: torch.Tensor, depth: int = LATENT_DEPTH) -> list[torch.Tensor]:
    """bool [B, 2^d, 2^d, 2^d] per depth d = 0..depth: every covered coarse cell is FREE (outside: FREE).

    coarse_state: uint8 [B, X, Y, Z] (or [X, Y, Z]) of {UNKNOWN, FREE, OCCUPIED}, sides <= 2^depth.
    """
    state = coarse_state if coarse_state.dim() == 4 else coarse_state[None]
    n = 1 << depth
    not_free = torch.zeros(state.shape[0], n, n, n, dtype=torch.bool, device=state.device)
    not_free[:, : state.shape[1], : state.shape[2], : state.shape[3]] = state != FREE
    return [~level for level in occupancy_pyramid(not_free, depth)]


def seen_share(fine_state: torch.Tensor, factor: tuple[int, int, int]) -> torch.Tensor:
    """float32 [B, cx, cy, cz]: share of each coarse cell's voxels that fine_state uint8 [B, X, Y, Z] saw (not
    UNKNOWN)."""
    b, x, y, z = fine_state.shape
    fx, fy, fz = factor
    seen = (fine_state != UNKNOWN).float().reshape(b, x // fx, fx, y // fy, fy, z // fz, fz)
    return seen.mean(dim=(2, 4, 6))


def observed_rows(input_graphs: OctreeGraphs, rows: torch.Tensor, coarse_state: torch.Tensor | None,
                  seen: torch.Tensor | None = None, min_seen: float = 0.0) -> torch.Tensor:
    """bool [M]: rows `rows` of the input's depth-5 graph that the input observed (see the module doc);
    seen: float32 [B, cx, cy, cz] share of each cell's voxels the scan saw (`seen_share`), or None."""
    g, octree = input_graphs.graphs[LATENT_DEPTH], input_graphs.octree
    depth, index = g.node_depth[rows], g.node_index[rows]
    observed = torch.zeros_like(rows, dtype=torch.bool)
    at5 = depth == LATENT_DEPTH
    observed[at5] = octree.split[LATENT_DEPTH][index[at5]]
    if seen is not None and min_seen > 0:
        c, b = octree.coord[LATENT_DEPTH][index[at5]], octree.batch[LATENT_DEPTH][index[at5]]
        inside = (c < torch.tensor(seen.shape[1:], device=c.device)).all(1)
        share = torch.zeros(len(c), device=c.device)
        share[inside] = seen.to(c.device)[b[inside], c[inside, 0], c[inside, 1], c[inside, 2]]
        observed[at5] &= share >= min_seen
    if coarse_state is not None:
        free = free_pyramid(coarse_state.to(rows.device))
        for e in range(g.full_depth, LATENT_DEPTH):
            sel = depth == e
            c = octree.coord[e][index[sel]]
            observed[sel] = free[e][octree.batch[e][index[sel]], c[:, 0], c[:, 1], c[:, 2]]
    return observed


@torch.no_grad()
def known_latents(vae: GraphVAE, grid: torch.Tensor, graphs: OctreeGraphs,
                  coarse_state: torch.Tensor | np.ndarray | None = None, seen: torch.Tensor | None = None,
                  min_seen: float = 0.0) -> tuple[torch.Tensor, torch.Tensor]:
    """(x_ref float32 [N5, C] in VAE units, zero where unknown; mask float32 [N5, 1]) on graphs' depth-5 graph.

    grid: uint8 learning ids [B, X, Y, Z] of the labeled input (ignore = 255 for unlabeled hits); graphs: the
    completed structure of the same B scenes (depth-5 graph, any device); coarse_state: optional uint8
    [B, 32, 32, 16] (e.g. `coarse_tri_state`); seen / min_seen: see `observed_rows`. Outputs are on the VAE's
    device, on the rows of graphs' depth-5 graph.
    """
    if graphs.octree.batch_size != grid.shape[0]:
        raise ValueError(f"{grid.shape[0]} input grids for a structure of {graphs.octree.batch_size} scenes")
    posterior, input_graphs = vae.encode(grid)
    dev, target = posterior.mean.device, graphs.graphs[LATENT_DEPTH]
    src = find_rows(input_graphs, target.node_depth.to(dev), target.batch.to(dev), node_keys(graphs).to(dev))
    hit = torch.nonzero(src >= 0).squeeze(1)
    state = None if coarse_state is None else torch.as_tensor(coarse_state)
    hit = hit[observed_rows(input_graphs, src[hit], state, seen, min_seen)]
    x_ref = posterior.mean.new_zeros(target.num_nodes, posterior.mean.shape[1])
    x_ref[hit] = posterior.mean[src[hit]]
    mask = x_ref.new_zeros(target.num_nodes, 1)
    mask[hit] = 1.0
    return x_ref, mask
