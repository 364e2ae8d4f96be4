"""The octree of a batch of scenes with its dual graphs and the resampling maps between them."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from olsd_ros.octree.dual_graph import DualGraph, dual_graph
from olsd_ros.octree.octree import Octree
from olsd_ros.octree.resample import GraphResample
from olsd_ros.octree.sampling import sampling_map


@dataclass(frozen=True)
class OctreeGraphs:
    """octree; graphs[d]: the dual graph at depth d; resample[d]: rows between graphs d and d-1."""

    octree: Octree
    graphs: dict[int, DualGraph]
    resample: dict[int, GraphResample]
    cross_depth: bool

    @classmethod
    def build(cls, octree: Octree, depths: range | list[int], cross_depth: bool = True) -> OctreeGraphs:
        depths = sorted(depths)
        graphs = {d: dual_graph(octree, d, cross_depth) for d in depths}
        resample = {}
        for d in depths[1:]:
            m = sampling_map(octree, d)
            resample[d] = GraphResample.contiguous(m.leaf_coarse, m.split_coarse, m.num_coarse)
        return cls(octree, graphs, resample, cross_depth)

    def deepen(self, split: torch.Tensor) -> OctreeGraphs:
        """Grow the deepest level by `split` (bool [N_deepest]) and add the new graph and its resampling."""
        octree = self.octree.grow(split)
        d = octree.depth
        m = sampling_map(octree, d)
        return OctreeGraphs(octree, {**self.graphs, d: dual_graph(octree, d, self.cross_depth)},
                            {**self.resample, d: GraphResample.contiguous(m.leaf_coarse, m.split_coarse, m.num_coarse)},
                            self.cross_depth)

    def truncated(self, depth: int) -> OctreeGraphs:
        """Levels 0..depth of the octree and the graphs up to `depth`."""
        if depth >= self.octree.depth:
            return self
        return OctreeGraphs(self.octree.truncated(depth), {d: g for d, g in self.graphs.items() if d <= depth},
                            {d: r for d, r in self.resample.items() if d <= depth}, self.cross_depth)

    def level_rows(self, depth: int) -> slice:
        """Rows of graph `depth` that are the nodes of octree level `depth` (after the shared leaves)."""
        return slice(self.graphs[depth].num_leaves, self.graphs[depth].num_nodes)


def conv_args(g: DualGraph) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """(edge_index, edge_type, node_type, batch) as the graph layers take them."""
    return g.edge_index, g.edge_type, g.node_type, g.batch
