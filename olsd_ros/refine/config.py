"""Everything needed to rebuild a refinement head: grid, classes and layer sizes."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from olsd_ros.config import ConfigError, dataclass_from
from olsd_ros.refine.model import RefineHead

Shape3 = tuple[int, int, int]


@dataclass(frozen=True)
class RefineConfig:
    """`grid` (X, Y, Z) and `num_classes` of the spec; `embed` features per (class, tri-state) of a voxel;
    `squeeze` BEV channels after the 1x1 conv; `channels` per 2D U-Net level; `head_channels` features per voxel;
    `reach` how far (voxels in x, y) from the completion's surfaces the head classifies; `prior` the initial
    logit of the input class; `threshold` the share of probability the non-empty classes need for a voxel to be
    occupied; `evidence` the decoder evidence channels the head reads (0: none, 2: P(occupied), P(likeliest
    class)); `mirror` whether it decides on the mean of its probabilities for the scene and for the scene's
    mirror image in y (twice the head's cost; chosen on validation frames with `olsd refine eval --mirror`)."""

    grid: Shape3 = (256, 256, 32)
    num_classes: int = 20
    embed: int = 4
    squeeze: int = 32
    channels: tuple[int, ...] = (16, 32, 48)
    groups: int = 8
    head_channels: int = 4
    reach: int = 2
    prior: float = 4.0
    threshold: float = 0.5
    evidence: int = 0
    mirror: bool = False

    def __post_init__(self) -> None:
        factor = 2 ** (len(self.channels) - 1)
        if not self.channels or any(g % factor for g in self.grid[:2]):
            raise ConfigError(f"refine model: {len(self.channels)} levels need X, Y of {self.grid} divisible "
                              f"by {factor}")
        if not 0.0 < self.threshold < 1.0:
            raise ConfigError(f"refine model: threshold must lie in (0, 1), got {self.threshold}")
        if self.evidence not in (0, 2):
            raise ConfigError(f"refine model: evidence must be 0 or 2 channels, got {self.evidence}")
        if min(self.embed, self.squeeze, self.head_channels) < 1 or self.num_classes < 2 or self.reach < 0:
            raise ConfigError("refine model: embed, squeeze and head_channels must be >= 1, num_classes >= 2, "
                              "reach >= 0")

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> RefineConfig:
        """From a YAML mapping (lists for tuples); ConfigError on unknown keys or values of the wrong type."""
        return dataclass_from(cls, values, "refine model")

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        for key in ("grid", "channels"):
            d[key] = list(d[key])
        return d

    def build(self) -> RefineHead:
        return RefineHead(self.grid[2], self.num_classes, self.embed, self.squeeze, self.channels, self.groups,
                          self.head_channels, self.reach, self.prior, self.threshold, self.evidence,
                          self.mirror)
