"""The latent denoiser: a dual-octree-graph U-Net with a timestep embedding (FiLM) on the depth-5 graph.

Level i works on the dual graph of depth 5 - i with `channels[i]` features (node types: depths full..5-i).
Down: TimestepResBlocks, then GraphDownsample (8 siblings -> parent, leaves 1:1) to the next coarser graph;
middle: one block at the coarsest level; up: the level's skip concatenated, blocks, GraphUpsample to the finer
graph. Every layer acts per node or along edges within a scene, and the norms are per scene, so the scenes of a
batch never mix. Output is zero-initialised (the network starts predicting 0). With `cond_channels` K > 0, a
per-node condition [N5, K] (olsd_ros.latent.condition) passes a node-wise MLP whose output is added to the input
convolution's (its last layer zero-initialised, so an unconditional model's weights start it unchanged).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn

from olsd_ros.latent.graphs import LATENT_DEPTH, unet_graphs
from olsd_ros.nn import GraphConv, GraphDownsample, GraphGroupNorm, GraphLinear, GraphUpsample, TimestepResBlock
from olsd_ros.nn.embedding import timestep_embedding
from olsd_ros.octree.graphs import OctreeGraphs, conv_args


def _blocks(n: int, in_c: int, out_c: int, emb_dim: int, node_types: int, groups: int,
            dropout: float) -> nn.ModuleList:
    return nn.ModuleList(TimestepResBlock(in_c if i == 0 else out_c, out_c, emb_dim, node_types, groups, dropout)
                         for i in range(n))


class LatentUNet(nn.Module):
    """forward(x_t [N5, latent_dim], t [B], graphs, cond [N5, K] | None) -> [N5, latent_dim] (eps, x0 or v),
    graphs of B scenes; cond None = the dropped condition (zeros).

    `graphs` needs the dual graphs of depths 5 - len(channels) + 1 .. 5 (rebuilt from its octree if missing).
    """

    def __init__(self, latent_dim: int, channels: Sequence[int] = (64, 128), blocks_per_level: int = 1,
                 groups: int = 8, dropout: float = 0.0, full_depth: int = 3, cond_channels: int = 0) -> None:
        super().__init__()
        self.channels, self.full_depth, self.cond_channels = list(channels), full_depth, cond_channels
        if not 1 <= len(self.channels) <= LATENT_DEPTH - full_depth + 1:
            raise ValueError(f"{len(self.channels)} levels do not fit depths {full_depth}..{LATENT_DEPTH}")
        c0, emb_dim = self.channels[0], 4 * self.channels[0]
        self.time_mlp = nn.Sequential(nn.Linear(c0, emb_dim), nn.SiLU(), nn.Linear(emb_dim, emb_dim))
        self.conv_in = GraphConv(latent_dim, c0, num_node_types=self.node_types(0))
        if cond_channels:
            self.cond_in = nn.Sequential(GraphLinear(cond_channels, c0), nn.SiLU(), GraphLinear(c0, c0))
            nn.init.zeros_(self.cond_in[2].weight)
            nn.init.zeros_(self.cond_in[2].bias)
        self.down, self.downsample, self.up, self.upsample = (nn.ModuleList() for _ in range(4))
        for i, ch in enumerate(self.channels):
            self.down.append(_blocks(blocks_per_level, ch, ch, emb_dim, self.node_types(i), groups, dropout))
            if i + 1 < len(self.channels):
                self.downsample.append(GraphDownsample(ch, self.channels[i + 1]))
        last = len(self.channels) - 1
        self.mid = _blocks(1, self.channels[-1], self.channels[-1], emb_dim, self.node_types(last), groups, dropout)
        for i in reversed(range(len(self.channels))):
            ch = self.channels[i]
            self.up.append(_blocks(blocks_per_level, 2 * ch, ch, emb_dim, self.node_types(i), groups, dropout))
            if i > 0:
                self.upsample.append(GraphUpsample(ch, self.channels[i - 1]))
        self.norm_out = GraphGroupNorm(c0, math.gcd(groups, c0))
        self.conv_out = GraphLinear(c0, latent_dim)
        nn.init.zeros_(self.conv_out.weight)
        nn.init.zeros_(self.conv_out.bias)

    def node_types(self, level: int) -> int:
        """Node types of the graph of level `level` (depth 5 - level): its depths full..5-level."""
        return LATENT_DEPTH - level - self.full_depth + 1

    @property
    def lowest_depth(self) -> int:
        return LATENT_DEPTH - len(self.channels) + 1

    def forward(self, x: torch.Tensor, t: torch.Tensor, graphs: OctreeGraphs,
                cond: torch.Tensor | None = None) -> torch.Tensor:
        graphs = unet_graphs(graphs, self.lowest_depth)
        g5 = graphs.graphs[LATENT_DEPTH]
        if x.shape[0] != g5.num_nodes:
            raise ValueError(f"latents have {x.shape[0]} rows, the depth-5 graph {g5.num_nodes} nodes")
        emb = self.time_mlp(timestep_embedding(t, self.channels[0]).to(x.dtype))
        h, skips = self.conv_in(x, *conv_args(g5)[:3]), []
        if self.cond_channels and cond is not None:
            if tuple(cond.shape) != (x.shape[0], self.cond_channels):
                raise ValueError(f"condition {tuple(cond.shape)}: expected ({x.shape[0]}, {self.cond_channels})")
            h = h + self.cond_in(cond.to(h.dtype))
        for i, blocks in enumerate(self.down):
            args = conv_args(graphs.graphs[LATENT_DEPTH - i])
            for block in blocks:
                h = block(h, emb, *args)
            skips.append(h)
            if i < len(self.downsample):
                h = self.downsample[i](h, graphs.resample[LATENT_DEPTH - i])
        for block in self.mid:
            h = block(h, emb, *conv_args(graphs.graphs[self.lowest_depth]))
        for j, blocks in enumerate(self.up):
            depth = self.lowest_depth + j
            args = conv_args(graphs.graphs[depth])
            h = torch.cat([h, skips.pop()], dim=1)
            for block in blocks:
                h = block(h, emb, *args)
            if j < len(self.upsample):
                h = self.upsample[j](h, graphs.resample[depth + 1])
        return self.conv_out(F.silu(self.norm_out(h, g5.batch, emb.shape[0])))
