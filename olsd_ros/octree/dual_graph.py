"""The dual octree graph of one depth: octree cubes as nodes, face adjacency as typed edges.

The graph at depth d (full_depth <= d <= octree.depth) has a node for every leaf of depths
full_depth..d-1 and for every node of depth d; together their cubes tile each scene's volume once.

Row order (global over the batch; the nn layers rely on it):
    [leaves of depth full_depth | leaves of full_depth+1 | ... | leaves of d-1 | all nodes of depth d]
each segment in octree order (batch, Morton key). So rows [num_leaves, N) are level d in octree order
(siblings = 8 consecutive rows), and the graph at d-1 starts with the same leaf rows as the graph at d
(see `olsd_ros.octree.sampling`).

Edges join nodes whose cubes share a face area, whatever their sizes. `edge_index` is (source, target),
messages flow source -> target (as in `olsd_ros.nn`), and `edge_type` is the side of the target on which
the source lies: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z, 6 self (one self loop per node). The edge set is
symmetric (an edge of type t comes with the reversed edge of type t ^ 1) and never joins two scenes.
Edges are sorted by (target, type, source), so each target's incoming edges are one contiguous run.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from olsd_ros.octree import morton
from olsd_ros.octree.octree import Octree

SELF_EDGE = 6
NUM_EDGE_TYPES = 7
DIRECTIONS = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))  # edge types 0..5


@dataclass(frozen=True)
class DualGraph:
    """A dual octree graph (see the module doc for its row order and edge types).

    edge_index: int64 [2, E] (source, target); edge_type: int64 [E] in 0..6; node_depth: int64 [N];
    node_index: int64 [N] row of each node in its octree level, to gather features from / scatter them to
    `octree.<field>[node_depth]`; batch: int64 [N]; num_leaves: rows before the depth-`depth` block.
    """

    depth: int
    full_depth: int
    edge_index: torch.Tensor
    edge_type: torch.Tensor
    node_depth: torch.Tensor
    node_index: torch.Tensor
    batch: torch.Tensor
    num_leaves: int

    @property
    def num_nodes(self) -> int:
        return self.node_depth.shape[0]

    @property
    def num_edges(self) -> int:
        return self.edge_type.shape[0]

    @property
    def node_type(self) -> torch.Tensor:
        """int64 [N]: node depth - full depth, in 0..depth - full_depth."""
        return self.node_depth - self.full_depth


def graph_segments(octree: Octree, depth: int) -> list[tuple[int, torch.Tensor]]:
    """The graph's rows as (octree depth, rows int64 [n] in that level) segments, in row order."""
    if not octree.full_depth <= depth <= octree.depth:
        raise ValueError(f"graph depth must be in {octree.full_depth}..{octree.depth}, got {depth}")
    leaves = [(e, torch.nonzero(octree.child[e] < 0).squeeze(1)) for e in range(octree.full_depth, depth)]
    return leaves + [(depth, torch.arange(octree.num_nodes(depth), device=octree.device))]


def dual_graph(octree: Octree, depth: int, cross_depth: bool = True) -> DualGraph:
    """The dual graph of `octree` at `depth`, batched over its scenes.

    cross_depth=False keeps only the edges between nodes of equal depth (what the paper's code does).
    """
    segments = graph_segments(octree, depth)
    node_depth = torch.cat([torch.full_like(idx, e) for e, idx in segments])
    node_index = torch.cat([idx for _, idx in segments])
    row_of = _rows_per_level(octree, segments)
    edges, start = [], 0
    for e, idx in segments:
        rows = torch.arange(start, start + idx.shape[0], device=octree.device)
        edges.append(_face_edges(octree, e, idx, rows, row_of, cross_depth))
        start += idx.shape[0]
    loops = torch.arange(start, device=octree.device)
    edges.append(torch.stack([loops, loops, torch.full_like(loops, SELF_EDGE)]))
    node, neighbour, typ = _sorted(torch.cat(edges, dim=1), start)
    batch = torch.cat([octree.batch[e][idx] for e, idx in segments])
    return DualGraph(depth=depth, full_depth=octree.full_depth, edge_index=torch.stack([neighbour, node]),
                     edge_type=typ, node_depth=node_depth, node_index=node_index, batch=batch,
                     num_leaves=start - octree.num_nodes(depth))


def _rows_per_level(octree: Octree, segments: list[tuple[int, torch.Tensor]]) -> dict[int, torch.Tensor]:
    """Per octree depth, int64 [N_e]: the graph row of each node of that level, -1 if not a graph node."""
    row_of, start = {}, 0
    for e, idx in segments:
        rows = torch.full((octree.num_nodes(e),), -1, dtype=torch.int64, device=octree.device)
        rows[idx] = torch.arange(start, start + idx.shape[0], device=octree.device)
        row_of[e], start = rows, start + idx.shape[0]
    return row_of


def _face_edges(octree: Octree, depth: int, idx: torch.Tensor, rows: torch.Tensor,
                row_of: dict[int, torch.Tensor], cross_depth: bool) -> torch.Tensor:
    """Edges int64 [3, E] (node, neighbour, type) found from the graph nodes `rows` (octree rows `idx` of `depth`).

    Each face looks up the same-size cube beside it, else its deepest existing ancestor (then a coarser leaf:
    the edge and its reverse are emitted here). A same-size cube that is split and not a graph node has finer
    graph nodes beside the face; they find this node themselves, so nothing is emitted.
    """
    n = idx.shape[0]
    directions = torch.tensor(DIRECTIONS, dtype=torch.int64, device=octree.device)
    coord = (octree.coord[depth][idx][None] + directions[:, None]).reshape(6 * n, 3)
    src = rows.repeat(6)
    typ = torch.arange(6, device=octree.device).repeat_interleave(n)
    batch = octree.batch[depth][idx].repeat(6)
    pending = ((coord >= 0) & (coord < (1 << depth))).all(dim=1)
    key = morton.encode(coord.clamp(0, (1 << depth) - 1), depth)
    dst = torch.full_like(src, -1)
    same = torch.zeros_like(pending)
    for e in range(depth, octree.full_depth - 1, -1):
        if octree.num_nodes(e) == 0:
            continue
        found = octree.find(e, morton.batch_key(key >> (3 * (depth - e)), batch, e))
        hit = pending & (found >= 0)
        dst = torch.where(hit, row_of[e][found.clamp(min=0)], dst)
        same |= hit & (e == depth)
        pending &= ~hit
    keep = (dst >= 0) & (same | cross_depth)
    coarser = keep & ~same
    forward = torch.stack([src[keep], dst[keep], typ[keep]])
    backward = torch.stack([dst[coarser], src[coarser], typ[coarser] ^ 1])
    return torch.cat([forward, backward], dim=1)


def _sorted(edges: torch.Tensor, num_nodes: int) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """(node, neighbour, type) rows of int64 [3, E], sorted by node, then type, then neighbour."""
    src, dst, typ = edges
    order = torch.argsort((src * NUM_EDGE_TYPES + typ) * num_nodes + dst)
    return src[order], dst[order], typ[order]
