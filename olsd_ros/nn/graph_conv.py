"""Graph convolution on a dual octree graph: a per-edge-type mean of neighbours, then one matmul.

Graph tensors (shared by all layers of `olsd_ros.nn`): x float [N, C]; edge_index int64 [2, E] with
row 0 the source j and row 1 the target i (messages flow j -> i); edge_type int64 [E] in
0..num_edge_types-1 (6 face directions + self = 6); node_type int64 [N] in 0..num_node_types-1.
"""

from __future__ import annotations

import math
import warnings

import torch
import torch.nn.functional as F
from torch import nn

NUM_EDGE_TYPES = 7
warnings.filterwarnings("ignore", message="Sparse CSR tensor support is in beta")


def mean_operators(edge_index: torch.Tensor, edge_type: torch.Tensor, num_nodes: int,
                   num_edge_types: int = NUM_EDGE_TYPES,
                   dtype: torch.dtype = torch.float32) -> tuple[torch.Tensor, ...]:
    """One sparse CSR [N, N] per edge type t: row i averages the sources of i's edges of type t (empty row: 0).

    Built once per graph and cached on `edge_index` (keyed by the tensors' identity and in-place versions), so
    every layer and every diffusion step over the same graph reuses them.
    """
    key = (id(edge_type), edge_type._version, edge_index._version, num_nodes, num_edge_types, dtype)
    cached = getattr(edge_index, "_olsd_mean_operators", None)
    if cached is not None and cached[0] == key:
        return cached[1]
    src, dst = edge_index[0], edge_index[1]
    order = torch.argsort(edge_type * num_nodes + dst, stable=True)  # by type, then target
    src, dst, etype = src[order], dst[order], edge_type[order]
    per_type = torch.bincount(etype, minlength=num_edge_types).tolist()
    ops, begin = [], 0
    for count in per_type:
        s, d = src[begin:begin + count], dst[begin:begin + count]
        begin += count
        degree = torch.bincount(d, minlength=num_nodes)
        crow = torch.zeros(num_nodes + 1, dtype=torch.int64, device=d.device)
        torch.cumsum(degree, 0, out=crow[1:])
        values = (1.0 / degree.clamp_min(1).to(dtype)).index_select(0, d)
        ops.append(torch.sparse_csr_tensor(crow, s, values, (num_nodes, num_nodes), check_invariants=False))
    edge_index._olsd_mean_operators = (key, tuple(ops))
    return tuple(ops)


def typed_mean(x: torch.Tensor, edge_index: torch.Tensor, edge_type: torch.Tensor,
               num_edge_types: int = NUM_EDGE_TYPES) -> torch.Tensor:
    """[N, num_edge_types, C]: for each target and edge type, the mean of x over those edges (0 if none)."""
    ops = mean_operators(edge_index, edge_type, x.shape[0], num_edge_types, x.dtype)
    return torch.stack([op @ x for op in ops], dim=1)


def with_node_type(x: torch.Tensor, node_type: torch.Tensor, num_node_types: int) -> torch.Tensor:
    """[N, C + num_node_types]: x concatenated with the one-hot node type (x unchanged if num_node_types == 0)."""
    if num_node_types == 0:
        return x
    return torch.cat([x, F.one_hot(node_type, num_node_types).to(x.dtype)], dim=1)


class GraphConv(nn.Module):
    """Dual octree graph conv: y_i = concat_t mean_{j ->_t i} [x_j, onehot(type_j)] @ W, W [T_e*(C+T_n), out_c],
    computed as sum_t A_t @ (h @ W_t) (or (A_t @ h) @ W_t when the output is wider): no [N, T_e*(C+T_n)] buffer.

    Forward: x [N, in_c], edge_index [2, E], edge_type [E], node_type [N] -> [N, out_c]. No bias (a norm follows).
    """

    def __init__(self, in_c: int, out_c: int, num_edge_types: int = NUM_EDGE_TYPES, num_node_types: int = 4):
        super().__init__()
        self.in_c, self.out_c = in_c, out_c
        self.num_edge_types, self.num_node_types = num_edge_types, num_node_types
        self.weight = nn.Parameter(torch.empty(num_edge_types * (in_c + num_node_types), out_c))
        self.reset_parameters()

    def reset_parameters(self) -> None:
        """Xavier-uniform with fans of num_edge_types * channels (each slot holds one neighbour mean)."""
        bound = math.sqrt(6.0 / (self.num_edge_types * (self.in_c + self.out_c)))
        nn.init.uniform_(self.weight, -bound, bound)

    def forward(self, x: torch.Tensor, edge_index: torch.Tensor, edge_type: torch.Tensor,
                node_type: torch.Tensor) -> torch.Tensor:
        h = with_node_type(x, node_type, self.num_node_types)
        ops = mean_operators(edge_index, edge_type, x.shape[0], self.num_edge_types, h.dtype)
        weight = self.weight.view(self.num_edge_types, h.shape[1], self.out_c)
        transform_first = self.out_c < h.shape[1]  # aggregate the narrower of input and output
        y = None
        for op, w in zip(ops, weight, strict=True):
            z = op @ (h @ w) if transform_first else (op @ h) @ w
            y = z if y is None else y + z
        return y

    def extra_repr(self) -> str:
        return (f"{self.in_c}, {self.out_c}, num_edge_types={self.num_edge_types}, "
                f"num_node_types={self.num_node_types}")


class GraphLinear(nn.Linear):
    """The 1x1 graph conv: the same linear map on every node, x [N, in_c] -> [N, out_c]."""
