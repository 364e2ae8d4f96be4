"""Moving features between the graph of depth d (fine) and the graph of depth d-1 (coarse).

Both graphs hold the same shared leaves; each split depth-(d-1) node of the coarse graph is replaced in
the fine graph by its 8 children. `GraphResample` gives the row maps; the modules group or split siblings.
"""

from __future__ import annotations

import torch
from torch import nn

from olsd_ros.octree.resample import GraphResample


def _assemble(rows_a: torch.Tensor, a: torch.Tensor, rows_b: torch.Tensor, b: torch.Tensor, n: int) -> torch.Tensor:
    """[n, C] with rows_a set to a and rows_b set to b (together they cover all n rows)."""
    out = a.new_empty(n, a.shape[1])
    out[rows_a] = a
    out[rows_b] = b
    return out


class GraphDownsample(nn.Module):
    """Fine [N_f, in_c] -> coarse [N_c, out_c]: the 8 children concatenated -> linear -> parent; leaves -> linear."""

    def __init__(self, in_c: int, out_c: int):
        super().__init__()
        self.children_linear = nn.Linear(8 * in_c, out_c)
        self.leaf_linear = nn.Linear(in_c, out_c)

    def forward(self, x: torch.Tensor, r: GraphResample) -> torch.Tensor:
        parents = self.children_linear(x.index_select(0, r.child_rows.flatten()).view(-1, 8 * x.shape[1]))
        return _assemble(r.keep_coarse, self.leaf_linear(x[r.keep_fine]), r.parent_rows, parents, r.num_coarse)


class GraphUpsample(nn.Module):
    """Coarse [N_c, in_c] -> fine [N_f, out_c]: parent -> linear -> 8 children; leaves -> linear."""

    def __init__(self, in_c: int, out_c: int):
        super().__init__()
        self.out_c = out_c
        self.children_linear = nn.Linear(in_c, 8 * out_c)
        self.leaf_linear = nn.Linear(in_c, out_c)

    def forward(self, x: torch.Tensor, r: GraphResample) -> torch.Tensor:
        children = self.children_linear(x[r.parent_rows]).view(-1, self.out_c)
        return _assemble(r.keep_fine, self.leaf_linear(x[r.keep_coarse]), r.child_rows.flatten(), children,
                         r.num_fine)


class GraphPool(nn.Module):
    """Fine [N_f, C] -> coarse [N_c, C]: a parent is the mean of its 8 children; leaves are copied."""

    def forward(self, x: torch.Tensor, r: GraphResample) -> torch.Tensor:
        return _assemble(r.keep_coarse, x[r.keep_fine], r.parent_rows, x[r.child_rows].mean(1), r.num_coarse)


class GraphUnpool(nn.Module):
    """Coarse [N_c, C] -> fine [N_f, C]: each child is a copy of its parent; leaves are copied."""

    def forward(self, x: torch.Tensor, r: GraphResample) -> torch.Tensor:
        children = x[r.parent_rows].repeat_interleave(8, dim=0)
        return _assemble(r.keep_fine, x[r.keep_coarse], r.child_rows.flatten(), children, r.num_fine)
