"""Everything needed to rebuild a structure-diffusion model: U-Net sizes, noise schedule, sampling defaults."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from olsd_ros.config import ConfigError, dataclass_from
from olsd_ros.diffusion import BETA_SCHEDULES, PREDICTION_TYPES, NoiseSchedule
from olsd_ros.diffusion.sampler import Sampler
from olsd_ros.structure.condition import FEATURES
from olsd_ros.structure.unet import StructureUNet


@dataclass(frozen=True)
class StructureConfig:
    """`channels` per U-Net level; schedule of `num_train_timesteps`; `spacing`/`clip` are sampling defaults
    (clip clamps the predicted x0 to [-clip, clip]; the split grid lives in {-1, +1}). `condition`: the scan
    features the model takes (names of structure.condition.FEATURES, in that order; empty = unconditional);
    `cond_dropout`: share of training samples whose condition is dropped (so it also samples unconditionally
    and supports classifier-free guidance); `attention`: self-attention over the lowest level's cells
    (StructureUNet)."""

    channels: tuple[int, ...] = (32, 64, 128)
    blocks_per_level: int = 1
    groups: int = 8
    dropout: float = 0.0
    coarse: tuple[int, int, int] = (32, 32, 16)
    num_train_timesteps: int = 1000
    beta_schedule: str = "linear"
    beta_start: float = 1e-4
    beta_end: float = 0.02
    prediction_type: str = "epsilon"
    spacing: str = "trailing"
    clip: float | None = 1.0
    condition: tuple[str, ...] = ()
    cond_dropout: float = 0.0
    attention: bool = False

    def __post_init__(self) -> None:
        if self.condition and self.condition != FEATURES:
            raise ConfigError(f"structure model: condition {list(self.condition)} must be [] or all of "
                              f"{list(FEATURES)} in that order")
        if not 0.0 <= self.cond_dropout < 1.0:
            raise ConfigError(f"structure model: cond_dropout must be in [0, 1), got {self.cond_dropout}")
        if self.beta_schedule not in BETA_SCHEDULES:
            raise ConfigError(f"structure model: beta_schedule {self.beta_schedule!r} not in {BETA_SCHEDULES}")
        if self.prediction_type not in PREDICTION_TYPES:
            raise ConfigError(f"structure model: prediction_type {self.prediction_type!r} not in {PREDICTION_TYPES}")
        factor = 2 ** (len(self.channels) - 1)
        if not self.channels or any(c % factor for c in self.coarse):
            raise ConfigError(f"structure model: {len(self.channels)} levels need the coarse grid {self.coarse} "
                              f"divisible by {factor}")

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> StructureConfig:
        """From a YAML mapping (lists for tuples); ConfigError on unknown keys or values of the wrong type."""
        values = dict(values)
        if values.get("condition") is None:
            values.pop("condition", None)
        return dataclass_from(cls, values, "structure model")

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["channels"], d["coarse"], d["condition"] = list(self.channels), list(self.coarse), list(self.condition)
        return d

    def build_unet(self) -> StructureUNet:
        return StructureUNet(self.channels, self.blocks_per_level, 1, self.groups, self.dropout, len(self.condition),
                             self.attention)

    @property
    def conditional(self) -> bool:
        return bool(self.condition)

    def build_schedule(self) -> NoiseSchedule:
        return NoiseSchedule(self.num_train_timesteps, self.beta_schedule, self.beta_start, self.beta_end)

    def build_sampler(self, eta: float = 0.0) -> Sampler:
        """DDIM with `eta` on this model's schedule, prediction type, spacing and clip."""
        return Sampler(self.build_schedule(), self.prediction_type, "ddim", eta, self.spacing, self.clip)
