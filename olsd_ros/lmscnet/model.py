"""An LMSCNet-style SSC network (Roldao et al. 2020): a 2D U-Net over the bird's-eye view of the input occupancy,
with the height as channels, lifted back to 3D and classified per voxel by a small 3D head.

occupancy bool [B, X, Y, Z] -> BEV [B, Z, X, Y] -> U-Net -> [B, F * Z, X, Y] -> [B, F, X, Y, Z] -> residual 3D
convs -> logits [B, C, X, Y, Z]. The 3D head and the logits are stored channels-last (the cheap layout on CPU);
`logits.movedim(1, -1)` is contiguous.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn

from olsd_ros.nn.conv3d import Conv3d

STAGE = "lmscnet"
LABEL_SLAB = 16  # x-slices per chunk of dense_labels (16 x 256 x 32 voxels x 20 logits: 10 MB)


def group_norm(channels: int, groups: int) -> nn.GroupNorm:
    """GroupNorm with the largest group count <= `groups` that divides `channels`."""
    return nn.GroupNorm(math.gcd(groups, channels), channels)


class ConvBlock2d(nn.Module):
    """(3x3 conv, GroupNorm, ReLU) x 2: [B, Cin, H, W] -> [B, Cout, H, W]."""

    def __init__(self, in_channels: int, out_channels: int, groups: int) -> None:
        super().__init__()
        self.layers = nn.Sequential(
            nn.Conv2d(in_channels, out_channels, 3, padding=1), group_norm(out_channels, groups), nn.ReLU(),
            nn.Conv2d(out_channels, out_channels, 3, padding=1), group_norm(out_channels, groups), nn.ReLU())

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.layers(x)


class Down2d(nn.Module):
    """2x2 max-pool then a ConvBlock2d: [B, Cin, H, W] -> [B, Cout, H/2, W/2]."""

    def __init__(self, in_channels: int, out_channels: int, groups: int) -> None:
        super().__init__()
        self.block = ConvBlock2d(in_channels, out_channels, groups)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.block(F.max_pool2d(x, 2))


class Up2d(nn.Module):
    """2x transposed conv, concat with the skip, ConvBlock2d: [B, Cin, H/2, W/2], [B, Cs, H, W] -> [B, Cs, H, W]."""

    def __init__(self, in_channels: int, skip_channels: int, groups: int) -> None:
        super().__init__()
        self.up = nn.ConvTranspose2d(in_channels, skip_channels, 2, stride=2)
        self.block = ConvBlock2d(2 * skip_channels, skip_channels, groups)

    def forward(self, x: torch.Tensor, skip: torch.Tensor) -> torch.Tensor:
        return self.block(torch.cat([self.up(x), skip], dim=1))


class BEVUNet(nn.Module):
    """2D U-Net: [B, Cin, X, Y] -> [B, channels[0], X, Y]; X, Y divisible by 2^(levels - 1)."""

    def __init__(self, in_channels: int, channels: Sequence[int], groups: int) -> None:
        super().__init__()
        channels = list(channels)
        self.inc = ConvBlock2d(in_channels, channels[0], groups)
        self.downs = nn.ModuleList(Down2d(a, b, groups) for a, b in zip(channels[:-1], channels[1:], strict=True))
        self.ups = nn.ModuleList(Up2d(b, a, groups) for a, b in zip(channels[:-1], channels[1:], strict=True))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        skips = [self.inc(x)]
        for down in self.downs:
            skips.append(down(skips[-1]))
        h = skips.pop()
        for up in reversed(self.ups):
            h = up(h, skips.pop())
        return h


class ResConv3d(nn.Module):
    """x + conv3x3x3(ReLU(x)) at `dilation`, channels-last: [B, F, X, Y, Z] -> [B, F, X, Y, Z]."""

    def __init__(self, channels: int, dilation: int) -> None:
        super().__init__()
        self.conv = Conv3d(channels, channels, 3, padding=dilation, dilation=dilation)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.conv(F.relu(x)).add_(x)

    def at(self, x: torch.Tensor, rows: torch.Tensor) -> torch.Tensor:
        """forward's output [M, F] at `rows` int64 [M] (flat indices into [B, X, Y, Z]) only: each row's 3x3x3
        neighbourhood of ReLU(x) (zero outside the grid) gathered and multiplied by the kernel as one matrix. The
        same values as forward(x) there (up to float summation order), at a cost that scales with M; x may be
        any strided view (nothing dense is copied)."""
        b, f, nx, ny, nz = x.shape
        d = int(self.conv.dilation[0])
        bi, rest = rows.div(nx * ny * nz, rounding_mode="floor"), rows.remainder(nx * ny * nz)
        centre = (bi, rest.div(ny * nz, rounding_mode="floor"), rest.div(nz, rounding_mode="floor").remainder(ny),
                  rest.remainder(nz))
        k = torch.arange(-1, 2, device=x.device) * d
        grid = torch.meshgrid(k, k, k, indexing="ij")  # offsets in (kx, ky, kz) order, the kernel's
        sizes = (nx, ny, nz)
        near = [c[:, None] + o.reshape(1, -1) for c, o in zip(centre[1:], grid, strict=True)]  # 3 x [M, 27]
        inside = torch.ones_like(near[0], dtype=torch.bool)
        for n, size in zip(near, sizes, strict=True):
            inside &= (n >= 0) & (n < size)
        channels_last = x.movedim(1, -1)
        clamped = [n.clamp(0, size - 1) for n, size in zip(near, sizes, strict=True)]
        patches = channels_last[(bi[:, None], *clamped)]
        patches = (F.relu(patches) * inside[..., None]).reshape(rows.numel(), -1)  # [M, 27 * F], (kx, ky, kz, f)
        kernel = self.conv.weight.permute(0, 2, 3, 4, 1).reshape(f, -1)  # [F, 27 * F], the same order
        return channels_last[centre] + torch.addmm(self.conv.bias, patches, kernel.t())


class HeightHead3d(nn.Module):
    """BEV features [B, Cin, X, Y] -> logits [B, C, X, Y, Z]: a 1x1 conv to F * Z channels, reshaped to
    F features per voxel, residual 3D convs, then a per-voxel linear classifier."""

    def __init__(self, in_channels: int, height: int, features: int, dilations: Sequence[int],
                 num_classes: int) -> None:
        super().__init__()
        self.height, self.features = height, features
        self.lift = nn.Conv2d(in_channels, features * height, 1)
        self.blocks = nn.Sequential(*(ResConv3d(features, d) for d in dilations))
        self.classifier = nn.Linear(features, num_classes)

    def _lifted(self, bev: torch.Tensor) -> torch.Tensor:
        """[B, F, X, Y, Z], channels-last (memory [B, X, Y, Z, F]): the 1x1 lift, whose output channel f * Z + z is
        voxel z's feature f, as one matrix product with its rows reordered to (z, f), so no transpose of the
        lifted volume is needed."""
        b, c, x, y = bev.shape
        weight = self.lift.weight.view(self.features, self.height, c).transpose(0, 1).reshape(-1, c)
        bias = self.lift.bias.view(self.features, self.height).t().reshape(-1)
        out = torch.addmm(bias, bev.permute(0, 2, 3, 1).reshape(-1, c), weight.t())  # [B * X * Y, Z * F]
        return out.view(b, x, y, self.height, self.features).permute(0, 4, 1, 2, 3)

    def voxel_features(self, bev: torch.Tensor) -> torch.Tensor:
        """[B, X, Y, Z, F]: the per-voxel features the classifier reads."""
        return F.relu(self.blocks(self._lifted(bev))).movedim(1, -1)

    def forward(self, bev: torch.Tensor) -> torch.Tensor:
        return self.classifier(self.voxel_features(bev)).movedim(-1, 1)

    def voxel_logits(self, bev: torch.Tensor, voxels: torch.Tensor) -> torch.Tensor:
        """Logits [M, C] at the True voxels of bool voxels [B, X, Y, Z] (row-major order): forward's values there,
        with the last residual conv evaluated at those voxels only (ResConv3d.at; the dense 3D conv over every
        voxel dominates the cost when M is a scan's hits)."""
        h = self._lifted(bev)
        if len(self.blocks) == 0:
            return self.classifier(F.relu(h.movedim(1, -1)[voxels]))
        if len(self.blocks) > 1:
            h = self.blocks[:-1](h)
        return self.classifier(F.relu(self.blocks[-1].at(h, voxels.reshape(-1).nonzero().squeeze(1))))


class LMSCNet(nn.Module):
    """Occupancy [B, X, Y, Z] (bool or float) -> class logits [B, num_classes, X, Y, Z]."""

    def __init__(self, height: int, num_classes: int, channels: Sequence[int] = (16, 32, 48, 64), groups: int = 8,
                 head_channels: int = 4, head_dilations: Sequence[int] = (1, 2)) -> None:
        super().__init__()
        self.height, self.factor = height, 2 ** (len(channels) - 1)
        self.unet = BEVUNet(height, channels, groups)
        self.head = HeightHead3d(channels[0], height, head_channels, head_dilations, num_classes)

    def forward(self, occupancy: torch.Tensor) -> torch.Tensor:
        return self.head(self.unet(self._bev(occupancy)))

    def _bev(self, occupancy: torch.Tensor) -> torch.Tensor:
        """[B, Z, X, Y] float BEV input of occupancy [B, X, Y, Z]; ValueError on a shape the U-Net cannot take."""
        if occupancy.dim() != 4 or occupancy.shape[3] != self.height or any(s % self.factor
                                                                              for s in occupancy.shape[1:3]):
            raise ValueError(f"LMSCNet needs occupancy [B, X, Y, {self.height}] with X, Y divisible by "
                             f"{self.factor}, got {tuple(occupancy.shape)}")
        return occupancy.float().permute(0, 3, 1, 2)

    def voxel_features(self, occupancy: torch.Tensor) -> torch.Tensor:
        """[B, X, Y, Z, F]: the per-voxel features `head.classifier` reads (forward = their logits)."""
        return self.head.voxel_features(self.unet(self._bev(occupancy)))

    def voxel_logits(self, occupancy: torch.Tensor, voxels: torch.Tensor) -> torch.Tensor:
        """Class logits [M, C] of the voxels where bool voxels [B, X, Y, Z] is True only (row-major order): the
        same values as forward's there, without the dense [B, C, X, Y, Z] nor the last 3D conv over every voxel."""
        return self.head.voxel_logits(self.unet(self._bev(occupancy)), voxels)

    def labels(self, occupancy: torch.Tensor) -> torch.Tensor:
        """uint8 [B, X, Y, Z]: forward's argmax class (predict_labels of forward), without the dense logits."""
        return dense_labels(self.head.classifier, self.voxel_features(occupancy))


def dense_labels(classifier: nn.Linear, features: torch.Tensor) -> torch.Tensor:
    """uint8 [B, X, Y, Z]: the argmax class of classifier(features) for features float [B, X, Y, Z, F], LABEL_SLAB
    x-slices at a time (the logits of all voxels, 168 MB on the kitti grid, never coexist)."""
    out = torch.empty(features.shape[:4], dtype=torch.uint8, device=features.device)
    for x in range(0, features.shape[1], LABEL_SLAB):
        out[:, x:x + LABEL_SLAB] = classifier(features[:, x:x + LABEL_SLAB]).argmax(-1)
    return out


def ssc_loss(logits: torch.Tensor, target: torch.Tensor, weights: torch.Tensor | None = None,
             ignore_index: int = 255) -> torch.Tensor:
    """Class-weighted cross-entropy of logits [B, C, X, Y, Z] against target [B, X, Y, Z], skipping `ignore_index`;
    0 (with a zero gradient) where no voxel is scored, e.g. a crop of an empty yard corner (the mean would be 0 / 0)."""
    flat = logits.movedim(1, -1).reshape(-1, logits.shape[1])
    if not bool((target != ignore_index).any()):
        return flat.sum() * 0.0
    return F.cross_entropy(flat, target.reshape(-1).long(), weight=weights, ignore_index=ignore_index)


def predict_labels(logits: torch.Tensor) -> torch.Tensor:
    """uint8 [B, X, Y, Z]: the argmax class of logits [B, C, X, Y, Z]."""
    return logits.movedim(1, -1).argmax(-1).to(torch.uint8)
