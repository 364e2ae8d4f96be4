"""Everything needed to rebuild an LMSCNet-style network: grid, classes and layer sizes."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from olsd_ros.config import ConfigError, dataclass_from
from olsd_ros.lmscnet.model import LMSCNet

Shape3 = tuple[int, int, int]


@dataclass(frozen=True)
class LMSCNetConfig:
    """`grid` (X, Y, Z) of the spec; `channels` per 2D U-Net level (resolution X / 2^i); `head_channels` features
    per voxel of the 3D head and one residual 3x3x3 conv per entry of `head_dilations`."""

    grid: Shape3 = (256, 256, 32)
    num_classes: int = 20
    channels: tuple[int, ...] = (16, 32, 48, 64)
    groups: int = 8
    head_channels: int = 4
    head_dilations: tuple[int, ...] = (1, 2)

    def __post_init__(self) -> None:
        factor = 2 ** (len(self.channels) - 1)
        if not self.channels or any(g % factor for g in self.grid[:2]):
            raise ConfigError(f"lmscnet model: {len(self.channels)} levels need X, Y of {self.grid} divisible "
                              f"by {factor}")
        if self.num_classes < 2 or self.head_channels < 1:
            raise ConfigError(f"lmscnet model: num_classes {self.num_classes} must be >= 2 and head_channels "
                              f"{self.head_channels} >= 1")

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> LMSCNetConfig:
        """From a YAML mapping (lists for tuples); ConfigError on unknown keys or values of the wrong type."""
        return dataclass_from(cls, values, "lmscnet model")

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        for key in ("grid", "channels", "head_dilations"):
            d[key] = list(d[key])
        return d

    def build(self) -> LMSCNet:
        return LMSCNet(self.grid[2], self.num_classes, self.channels, self.groups, self.head_channels,
                       self.head_dilations)
