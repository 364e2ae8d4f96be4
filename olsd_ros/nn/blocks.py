"""Residual blocks of graph convs: the VAE's `GraphResBlock` and the diffusion U-Net's `TimestepResBlock`."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from olsd_ros.nn.graph_conv import NUM_EDGE_TYPES, GraphConv, GraphLinear
from olsd_ros.nn.norm import GraphGroupNorm


class GraphResBlock(nn.Module):
    """norm -> SiLU -> conv -> norm -> SiLU -> dropout -> conv, plus a skip (linear when in_c != out_c).

    Each norm uses gcd(groups, channels) groups. Forward: x [N, in_c], edge_index [2, E], edge_type [E],
    node_type [N], batch [N], num_scenes B (default batch.max() + 1) -> [N, out_c].
    """

    def __init__(self, in_c: int, out_c: int, num_node_types: int = 4, groups: int = 32, dropout: float = 0.0,
                 num_edge_types: int = NUM_EDGE_TYPES):
        super().__init__()
        self.norm1 = GraphGroupNorm(in_c, math.gcd(groups, in_c))
        self.conv1 = GraphConv(in_c, out_c, num_edge_types, num_node_types)
        self.norm2 = GraphGroupNorm(out_c, math.gcd(groups, out_c))
        self.dropout = nn.Dropout(dropout)
        self.conv2 = GraphConv(out_c, out_c, num_edge_types, num_node_types)
        self.skip = nn.Identity() if in_c == out_c else GraphLinear(in_c, out_c)

    def forward(self, x: torch.Tensor, edge_index: torch.Tensor, edge_type: torch.Tensor, node_type: torch.Tensor,
                batch: torch.Tensor, num_scenes: int | None = None) -> torch.Tensor:
        b = int(batch.max()) + 1 if num_scenes is None else num_scenes
        return self._run(x, edge_index, edge_type, node_type, batch, b, None)

    def _run(self, x: torch.Tensor, edge_index: torch.Tensor, edge_type: torch.Tensor, node_type: torch.Tensor,
             batch: torch.Tensor, num_scenes: int, film: tuple[torch.Tensor, torch.Tensor] | None) -> torch.Tensor:
        """The block body; film = (scale, shift) [N, out_c] modulates the second norm's output as h * (1 + s) + t."""
        h = self.conv1(F.silu(self.norm1(x, batch, num_scenes)), edge_index, edge_type, node_type)
        h = self.norm2(h, batch, num_scenes)
        if film is not None:
            h = h * (1 + film[0]) + film[1]
        h = self.conv2(self.dropout(F.silu(h)), edge_index, edge_type, node_type)
        return self.skip(x) + h


class TimestepResBlock(GraphResBlock):
    """A `GraphResBlock` conditioned on a per-scene embedding emb [B, emb_dim] by FiLM after the first conv.

    scale, shift = Linear(SiLU(emb))[batch]; the last conv starts at zero, so the block starts as its skip.
    Forward: x [N, in_c], emb [B, emb_dim], edge_index, edge_type, node_type, batch -> [N, out_c].
    """

    def __init__(self, in_c: int, out_c: int, emb_dim: int, num_node_types: int = 4, groups: int = 32,
                 dropout: float = 0.0, num_edge_types: int = NUM_EDGE_TYPES):
        super().__init__(in_c, out_c, num_node_types, groups, dropout, num_edge_types)
        self.emb = nn.Sequential(nn.SiLU(), nn.Linear(emb_dim, 2 * out_c))
        nn.init.zeros_(self.conv2.weight)

    def forward(self, x: torch.Tensor, emb: torch.Tensor, edge_index: torch.Tensor, edge_type: torch.Tensor,
                node_type: torch.Tensor, batch: torch.Tensor) -> torch.Tensor:
        scale, shift = self.emb(emb).index_select(0, batch).chunk(2, dim=1)
        return self._run(x, edge_index, edge_type, node_type, batch, emb.shape[0], (scale, shift))
