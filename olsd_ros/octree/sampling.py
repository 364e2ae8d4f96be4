"""Down- and upsampling between the dual graphs of depths d and d-1 of one octree.

With the row order of `olsd_ros.octree.dual_graph`, the graph at d is
    [leaves of depths full..d-1 (num_leaves rows) | children of the split depth-(d-1) nodes, 8 per node]
and the graph at d-1 holds the same leaves (those of depth d-1 now inside its depth-(d-1) block) plus the
split depth-(d-1) nodes. Downsampling copies the leaves 1:1 and pools each group of 8 siblings into its
parent; upsampling is the reverse. `olsd_ros.nn.resample.GraphResample.contiguous(m.leaf_coarse,
m.split_coarse, m.num_coarse)` is this layout.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from olsd_ros.octree.dual_graph import graph_segments
from olsd_ros.octree.octree import Octree


@dataclass(frozen=True)
class SamplingMap:
    """Row maps between the fine graph (depth d, N_fine rows) and the coarse graph (depth d-1, num_coarse rows).

    parent: int64 [N_fine], the coarse row covering each fine row; leaf_coarse: int64 [num_leaves], the coarse
    rows of fine rows 0..num_leaves-1 (1:1); split_coarse: int64 [S], the coarse rows of the split depth-(d-1)
    nodes, whose children are fine rows num_leaves + 8k .. num_leaves + 8k + 7 (N_fine = num_leaves + 8S).
    """

    parent: torch.Tensor
    leaf_coarse: torch.Tensor
    split_coarse: torch.Tensor
    num_leaves: int
    num_coarse: int


def sampling_map(octree: Octree, depth: int) -> SamplingMap:
    """The map between the graphs of `depth` and `depth - 1` (full_depth < depth <= octree.depth)."""
    if not octree.full_depth < depth <= octree.depth:
        raise ValueError(f"sampling depth must be in {octree.full_depth + 1}..{octree.depth}, got {depth}")
    shared = sum(idx.shape[0] for _, idx in graph_segments(octree, depth - 1)[:-1])
    split = octree.child[depth - 1] >= 0
    arange = torch.arange(shared, device=octree.device)
    leaf_coarse = torch.cat([arange, shared + torch.nonzero(~split).squeeze(1)])
    split_coarse = shared + torch.nonzero(split).squeeze(1)
    parent = torch.cat([leaf_coarse, split_coarse.repeat_interleave(8)])
    return SamplingMap(parent=parent, leaf_coarse=leaf_coarse, split_coarse=split_coarse,
                       num_leaves=leaf_coarse.shape[0], num_coarse=shared + octree.num_nodes(depth - 1))

