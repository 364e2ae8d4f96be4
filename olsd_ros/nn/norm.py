"""Group normalisation over the nodes of each scene of a batched graph."""

from __future__ import annotations

import torch
from torch import nn


class GraphGroupNorm(nn.Module):
    """Group norm with statistics per (scene, group), over that scene's nodes and the group's channels; affine.

    Forward: x [N, C], batch int64 [N] scene of each node, num_scenes B (default batch.max() + 1) -> [N, C].
    """

    def __init__(self, channels: int, groups: int = 32, eps: float = 1e-5):
        super().__init__()
        if channels % groups:
            raise ValueError(f"channels ({channels}) must be divisible by groups ({groups})")
        self.channels, self.groups, self.eps = channels, groups, eps
        self.weight = nn.Parameter(torch.ones(channels))
        self.bias = nn.Parameter(torch.zeros(channels))

    def forward(self, x: torch.Tensor, batch: torch.Tensor, num_scenes: int | None = None) -> torch.Tensor:
        n = x.shape[0]
        b = int(batch.max()) + 1 if num_scenes is None else num_scenes
        xg = x.reshape(n, self.groups, -1)
        count = (torch.bincount(batch, minlength=b) * xg.shape[2]).clamp_min_(1).to(x.dtype)[:, None]
        mean = x.new_zeros(b, self.groups).index_add_(0, batch, xg.sum(2)) / count
        xc = xg - mean.index_select(0, batch)[:, :, None]
        var = x.new_zeros(b, self.groups).index_add_(0, batch, xc.square().sum(2)) / count
        out = xc * torch.rsqrt(var + self.eps).index_select(0, batch)[:, :, None]
        return out.view(n, self.channels) * self.weight + self.bias

    def extra_repr(self) -> str:
        return f"{self.channels}, groups={self.groups}, eps={self.eps}"
