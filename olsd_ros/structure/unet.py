"""A small 3D U-Net over the coarse split grid [B, 1, 32, 32, 16] with a timestep embedding (FiLM).

Levels: `channels[i]` at resolution grid / 2^i (stride-2 conv down, nearest-upsample + conv up), skip
concatenation per level, two residual blocks in the middle, optionally with self-attention over every cell of the
lowest level between them (`attention`: the whole scene in one step, where the convolutions see a few cells).
A U-Net with more blocks per level or attention can start from a trained smaller one (`optional_keys`).
(32, 64, 128) works at 32x32x16, 16x16x8 and 8x8x4.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn

from olsd_ros.nn.conv3d import Conv3d
from olsd_ros.nn.embedding import timestep_embedding


def group_norm(channels: int, groups: int) -> nn.GroupNorm:
    """GroupNorm with the largest group count <= `groups` that divides `channels`."""
    return nn.GroupNorm(math.gcd(groups, channels), channels)


class ResBlock3d(nn.Module):
    """GroupNorm-SiLU-Conv x2 with a FiLM (scale, shift) from the timestep embedding; 1x1 conv skip if needed."""

    def __init__(self, in_channels: int, out_channels: int, emb_dim: int, groups: int = 8,
                 dropout: float = 0.0) -> None:
        super().__init__()
        self.norm1, self.conv1 = group_norm(in_channels, groups), Conv3d(in_channels, out_channels, 3, padding=1)
        self.film = nn.Linear(emb_dim, 2 * out_channels)
        self.norm2, self.conv2 = group_norm(out_channels, groups), Conv3d(out_channels, out_channels, 3, padding=1)
        self.dropout = nn.Dropout(dropout)
        self.skip = Conv3d(in_channels, out_channels, 1) if in_channels != out_channels else nn.Identity()
        nn.init.zeros_(self.conv2.weight)
        nn.init.zeros_(self.conv2.bias)

    def forward(self, x: torch.Tensor, emb: torch.Tensor) -> torch.Tensor:
        """x [B, Cin, X, Y, Z], emb [B, E] -> [B, Cout, X, Y, Z]."""
        h = self.conv1(F.silu(self.norm1(x)))
        scale, shift = self.film(F.silu(emb))[:, :, None, None, None].chunk(2, dim=1)
        h = self.norm2(h) * (1 + scale) + shift
        return self.skip(x) + self.conv2(self.dropout(F.silu(h)))


class SelfAttention3d(nn.Module):
    """Multi-head self-attention over the X * Y * Z cells of [B, C, X, Y, Z], residual: GroupNorm, one linear for
    q, k, v, scaled dot-product attention, a zero-initialized output projection (so a block added to a trained
    U-Net first leaves its output unchanged)."""

    def __init__(self, channels: int, heads: int = 4, groups: int = 8) -> None:
        super().__init__()
        if channels % heads:
            raise ValueError(f"SelfAttention3d: {channels} channels do not split into {heads} heads")
        self.heads = heads
        self.norm, self.qkv = group_norm(channels, groups), nn.Linear(channels, 3 * channels)
        self.proj = nn.Linear(channels, channels)
        nn.init.zeros_(self.proj.weight)
        nn.init.zeros_(self.proj.bias)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        b, c = x.shape[:2]
        tokens = self.norm(x).flatten(2).transpose(1, 2)  # [B, N, C]
        q, k, v = self.qkv(tokens).view(b, -1, 3, self.heads, c // self.heads).permute(2, 0, 3, 1, 4)
        h = F.scaled_dot_product_attention(q, k, v).transpose(1, 2).reshape(b, -1, c)
        return x + self.proj(h).transpose(1, 2).reshape(x.shape)


class Upsample3d(nn.Module):
    """Nearest x2 upsampling then a 3x3x3 conv."""

    def __init__(self, channels: int) -> None:
        super().__init__()
        self.conv = Conv3d(channels, channels, 3, padding=1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.conv(F.interpolate(x, scale_factor=2.0, mode="nearest"))


class StructureUNet(nn.Module):
    """Denoiser of the split grid: forward(x_t [B, C, X, Y, Z], t [B], cond [B, K, X, Y, Z] or None)
    -> [B, C, X, Y, Z] (eps, x0 or v). With `cond_channels` K > 0 the condition is concatenated to the input
    (None: all zeros, the dropped condition). X, Y, Z must be divisible by 2^(len(channels) - 1). `attention`:
    self-attention between the two middle blocks (SelfAttention3d).
    """

    def __init__(self, channels: Sequence[int] = (32, 64, 128), blocks_per_level: int = 1, in_channels: int = 1,
                 groups: int = 8, dropout: float = 0.0, cond_channels: int = 0, attention: bool = False) -> None:
        super().__init__()
        channels = list(channels)
        self.channels, emb_dim = channels, 4 * channels[0]
        self.cond_channels = cond_channels
        self.time_mlp = nn.Sequential(nn.Linear(channels[0], emb_dim), nn.SiLU(), nn.Linear(emb_dim, emb_dim))
        self.conv_in = Conv3d(in_channels + cond_channels, channels[0], 3, padding=1)
        self.down_blocks, self.downs = nn.ModuleList(), nn.ModuleList()
        prev = channels[0]
        for i, ch in enumerate(channels):
            self.down_blocks.append(nn.ModuleList(
                ResBlock3d(prev if b == 0 else ch, ch, emb_dim, groups, dropout) for b in range(blocks_per_level)))
            prev = ch
            if i < len(channels) - 1:
                self.downs.append(Conv3d(ch, ch, 3, stride=2, padding=1))
        self.mid = nn.ModuleList([ResBlock3d(prev, prev, emb_dim, groups, dropout) for _ in range(2)])
        self.mid_attention = SelfAttention3d(prev, groups=groups) if attention else None
        self.up_blocks, self.ups = nn.ModuleList(), nn.ModuleList()
        for i in reversed(range(len(channels))):
            ch = channels[i]
            self.up_blocks.append(nn.ModuleList(
                ResBlock3d(prev + ch if b == 0 else ch, ch, emb_dim, groups, dropout) for b in range(blocks_per_level)))
            prev = ch
            if i > 0:
                self.ups.append(Upsample3d(ch))
        self.norm_out = group_norm(channels[0], groups)
        self.conv_out = Conv3d(channels[0], in_channels, 3, padding=1)
        nn.init.zeros_(self.conv_out.weight)
        nn.init.zeros_(self.conv_out.bias)

    @property
    def optional_keys(self) -> tuple[str, ...]:
        """State-dict keys a grown U-Net may lack when it starts from a smaller one (--init-from): the attention
        block (its zero output projection) and every level's blocks after the first (same channels in and out,
        so an identity skip, and a zero last conv): both leave the trained U-Net's output unchanged."""
        grown = tuple(f"{part}.{i}.{b}." for part in ("down_blocks", "up_blocks")
                      for i in range(len(self.channels)) for b in range(1, len(self.down_blocks[0])))
        return tuple(k for k in self.state_dict() if k.startswith(("mid_attention.", *grown)))

    def check_shape(self, x: torch.Tensor) -> None:
        factor = 2 ** (len(self.channels) - 1)
        if x.dim() != 5 or any(s % factor for s in x.shape[2:]):
            raise ValueError(f"StructureUNet with {len(self.channels)} levels needs [B, C, X, Y, Z] with X, Y, Z "
                             f"divisible by {factor}, got {tuple(x.shape)}")

    def forward(self, x: torch.Tensor, t: torch.Tensor, cond: torch.Tensor | None = None) -> torch.Tensor:
        self.check_shape(x)
        emb = self.time_mlp(timestep_embedding(t, self.channels[0]).to(x.dtype))
        if self.cond_channels:
            if cond is None:
                cond = x.new_zeros((x.shape[0], self.cond_channels, *x.shape[2:]))
            elif cond.shape != (x.shape[0], self.cond_channels, *x.shape[2:]):
                raise ValueError(f"StructureUNet: condition {tuple(cond.shape)} does not match the sample "
                                 f"{tuple(x.shape)} with {self.cond_channels} condition channels")
            x = torch.cat([x, cond.to(x.dtype)], dim=1)
        elif cond is not None:
            raise ValueError("StructureUNet: this model was trained without condition channels")
        h, skips = self.conv_in(x), []
        for i, blocks in enumerate(self.down_blocks):
            for block in blocks:
                h = block(h, emb)
            skips.append(h)
            if i < len(self.downs):
                h = self.downs[i](h)
        h = self.mid[0](h, emb)
        if self.mid_attention is not None:
            h = self.mid_attention(h)
        h = self.mid[1](h, emb)
        for j, blocks in enumerate(self.up_blocks):
            h = torch.cat([h, skips.pop()], dim=1)
            for block in blocks:
                h = block(h, emb)
            if j < len(self.ups):
                h = self.ups[j](h)
        return self.conv_out(F.silu(self.norm_out(h)))
