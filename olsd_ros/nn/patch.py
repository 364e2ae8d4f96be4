"""Patches of a semantic voxel grid and the shared patch encoder / decoder of the patch VAE.

A grid [B, X, Y, Z] of class ids is cut into patches of (px, py, pz) voxels on a patch grid
[B, X/px, Y/py, Z/pz]. A patch is non-empty when a voxel holds a class other than empty (0) and ignore
(255): only those are encoded. The encoder gives ignore voxels an embedding of their own (index
num_classes, "unknown"), so partial inputs are told apart from free space; the decoder predicts the
num_classes classes only (train with cross-entropy, ignore_index=255).
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from olsd_ros.nn.conv3d import Conv3d
from olsd_ros.taxonomy import IGNORE

Patch = tuple[int, int, int]


def _blocks(grid: torch.Tensor, patch: Patch) -> torch.Tensor:
    """[B, X, Y, Z] -> [B, X/px, Y/py, Z/pz, px, py, pz]."""
    b, x, y, z = grid.shape
    px, py, pz = patch
    if x % px or y % py or z % pz:
        raise ValueError(f"grid {tuple(grid.shape[1:])} is not a multiple of the patch {patch}")
    return grid.view(b, x // px, px, y // py, py, z // pz, pz).permute(0, 1, 3, 5, 2, 4, 6)


def extract_patches(grid: torch.Tensor, patch: Patch,
                    ignore_index: int | None = IGNORE) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """The non-empty patches of grid [B, X, Y, Z] (int class ids).

    Returns patches [P, px, py, pz] (same dtype), coords int64 [P, 4] = (b, i, j, k) in row-major order,
    nonempty bool [B, X/px, Y/py, Z/pz]. Voxels equal to ignore_index do not make a patch non-empty.
    """
    blocks = _blocks(grid, patch)
    occupied = blocks != 0
    if ignore_index is not None:
        occupied &= blocks != ignore_index
    nonempty = occupied.flatten(4).any(dim=4)
    coords = nonempty.nonzero()
    return blocks[nonempty], coords, nonempty


def patches_at(grid: torch.Tensor, coords: torch.Tensor, patch: Patch) -> torch.Tensor:
    """The patches [P, px, py, pz] of grid [B, X, Y, Z] at patch coords int64 [P, 4] = (b, i, j, k)."""
    return _blocks(grid, patch)[coords.unbind(1)]


def scatter_patches(patches: torch.Tensor, coords: torch.Tensor, grid_shape: tuple[int, int, int, int],
                    fill: int = 0) -> torch.Tensor:
    """Inverse of `extract_patches`: patches [P, px, py, pz] at coords [P, 4] -> grid grid_shape, `fill` elsewhere."""
    b, x, y, z = grid_shape
    px, py, pz = patches.shape[1:]
    blocks = patches.new_full((b, x // px, y // py, z // pz, px, py, pz), fill)
    blocks[coords.unbind(1)] = patches
    return blocks.permute(0, 1, 4, 2, 5, 3, 6).reshape(b, x, y, z)


def _conv3d(in_c: int, out_c: int, patch: Patch) -> Conv3d:
    """A 'same' 3D conv with a 3-wide kernel along each patch axis of size > 1 (1 along the others, e.g. pz = 1)."""
    kernel = tuple(3 if s > 1 else 1 for s in patch)
    return Conv3d(in_c, out_c, kernel, padding=tuple(k // 2 for k in kernel))


class PatchEncoder(nn.Module):
    """Class ids [P, px, py, pz] (0..num_classes-1 or ignore_index) -> [P, out_c].

    Class embedding -> two 'same' 3D convs (SiLU) -> flatten -> MLP.
    """

    def __init__(self, num_classes: int, patch: Patch, out_c: int, embed_dim: int = 16, hidden: int = 32,
                 ignore_index: int = IGNORE):
        super().__init__()
        self.num_classes, self.ignore_index = num_classes, ignore_index
        self.embed = nn.Embedding(num_classes + 1, embed_dim)
        self.conv1 = _conv3d(embed_dim, hidden, patch)
        self.conv2 = _conv3d(hidden, hidden, patch)
        volume = patch[0] * patch[1] * patch[2]
        self.mlp = nn.Sequential(nn.Linear(hidden * volume, hidden * 2), nn.SiLU(), nn.Linear(hidden * 2, out_c))

    def forward(self, ids: torch.Tensor) -> torch.Tensor:
        ids = torch.where(ids == self.ignore_index, self.num_classes, ids).long()
        h = self.embed(ids).permute(0, 4, 1, 2, 3)
        h = F.silu(self.conv2(F.silu(self.conv1(h))))
        return self.mlp(h.flatten(1))


def patch_linear(conv: nn.Conv3d, patch: Patch) -> tuple[torch.Tensor, torch.Tensor]:
    """A 'same' conv over one patch as the dense linear map it is: weight [Cin * V, Cout * V] and bias [Cout * V]
    (V = px * py * pz voxels, channel-major flattening), read off the conv's response to the unit inputs."""
    volume = patch[0] * patch[1] * patch[2]
    basis = torch.eye(conv.in_channels * volume, device=conv.weight.device, dtype=conv.weight.dtype)
    bias = conv.bias.repeat_interleave(volume)
    weight = conv(basis.view(-1, conv.in_channels, *patch)).flatten(1) - bias
    return weight, bias


class PatchDecoder(nn.Module):
    """[P, in_c] -> logits [P, num_classes, px, py, pz]: MLP -> [P, hidden, px, py, pz] -> 'same' 3D convs.

    The convs run as their dense per-patch matrices (patch_linear: the same map, gradients included; a patch of
    4 x 4 x 1 voxels is too small for a conv kernel to be efficient, the GEMM is 2-4x faster on CPU, forward and
    backward), and the logits come as a view of class-innermost storage (the argmax over classes reads contiguous
    memory). With `low_precision` (inference only; GraphVAE.use_bf16_decoding sets it where
    config.bf16_supported) the GEMMs run in bfloat16 and the logits come back as float32: about half the time
    on a CPU with AVX512-BF16 or AMX."""

    def __init__(self, in_c: int, num_classes: int, patch: Patch, hidden: int = 32):
        super().__init__()
        self.patch, self.hidden = patch, hidden
        self.low_precision = False
        volume = patch[0] * patch[1] * patch[2]
        self.mlp = nn.Sequential(nn.Linear(in_c, hidden * 2), nn.SiLU(), nn.Linear(hidden * 2, hidden * volume))
        self.conv1 = _conv3d(hidden, hidden, patch)
        self.conv2 = _conv3d(hidden, num_classes, patch)

    def forward(self, z: torch.Tensor) -> torch.Tensor:
        if self.low_precision and not self.training:
            with torch.autocast(z.device.type, dtype=torch.bfloat16):
                return self._logits(z).float()
        return self._logits(z)

    def _logits(self, z: torch.Tensor) -> torch.Tensor:
        h = F.silu(self.mlp(z))
        weight, bias = patch_linear(self.conv1, self.patch)
        h = F.silu(torch.addmm(bias, h, weight))
        weight, bias = patch_linear(self.conv2, self.patch)
        c, volume = self.conv2.out_channels, weight.shape[1] // self.conv2.out_channels
        weight = weight.view(-1, c, volume).transpose(1, 2).reshape(weight.shape[0], -1)  # columns (voxel, class)
        bias = bias.view(c, volume).t().reshape(-1)
        h = torch.addmm(bias, h, weight)  # classes innermost: the argmax over them reads contiguous memory
        return h.view(z.shape[0], *self.patch, c).permute(0, 4, 1, 2, 3)
