"""Everything needed to rebuild a latent-diffusion model: U-Net sizes, noise schedule, sampling defaults."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import torch

from olsd_ros.config import ConfigError, dataclass_from
from olsd_ros.diffusion import BETA_SCHEDULES, PREDICTION_TYPES, NoiseSchedule
from olsd_ros.diffusion.sampler import Sampler
from olsd_ros.latent.graphs import LATENT_DEPTH
from olsd_ros.latent.unet import LatentUNet


@dataclass(frozen=True)
class LatentConfig:
    """`channels[i]` at graph depth 5 - i (at most 5 - full_depth + 1 levels); schedule of `num_train_timesteps`;
    `spacing` / `clip` (clamp of the predicted x0, in scaled units; None = off) are sampling defaults;
    `cond_channels` > 0: scan-conditioned (olsd_ros.latent.condition), trained with `cond_dropout`."""

    latent_dim: int = 16
    channels: tuple[int, ...] = (64, 128)
    blocks_per_level: int = 1
    groups: int = 8
    dropout: float = 0.0
    full_depth: int = 3
    cross_depth: bool = True
    num_train_timesteps: int = 1000
    beta_schedule: str = "linear"
    beta_start: float = 1e-4
    beta_end: float = 0.02
    prediction_type: str = "epsilon"
    spacing: str = "trailing"
    clip: float | None = None
    cond_channels: int = 0
    cond_dropout: float = 0.1

    def __post_init__(self) -> None:
        if self.beta_schedule not in BETA_SCHEDULES:
            raise ConfigError(f"latent model: beta_schedule {self.beta_schedule!r} not in {BETA_SCHEDULES}")
        if self.prediction_type not in PREDICTION_TYPES:
            raise ConfigError(f"latent model: prediction_type {self.prediction_type!r} not in {PREDICTION_TYPES}")
        if not 1 <= len(self.channels) <= LATENT_DEPTH - self.full_depth + 1:
            raise ConfigError(f"latent model: {len(self.channels)} levels do not fit graph depths "
                              f"{self.full_depth}..{LATENT_DEPTH}")
        if self.cond_channels < 0 or not 0.0 <= self.cond_dropout < 1.0:
            raise ConfigError(f"latent model: cond_channels {self.cond_channels} must be >= 0 and cond_dropout "
                              f"{self.cond_dropout} in [0, 1)")

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> LatentConfig:
        """From a YAML mapping (a list for channels); ConfigError on unknown keys or values of the wrong type."""
        return dataclass_from(cls, values, "latent model")

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["channels"] = list(self.channels)
        return d

    def build_unet(self) -> LatentUNet:
        return LatentUNet(self.latent_dim, self.channels, self.blocks_per_level, self.groups, self.dropout,
                          self.full_depth, self.cond_channels)

    def build_schedule(self) -> NoiseSchedule:
        return NoiseSchedule(self.num_train_timesteps, self.beta_schedule, self.beta_start, self.beta_end)

    def build_sampler(self, eta: float = 0.0) -> Sampler:
        """DDIM with `eta` on this model's schedule, prediction type, spacing and clip."""
        return Sampler(self.build_schedule(), self.prediction_type, "ddim", eta, self.spacing, self.clip)


@dataclass(frozen=True)
class LatentScale:
    """The VAE-unit <-> diffusion-unit map: scaled = (z - mean) / std, mean per channel [C], std one scalar."""

    mean: tuple[float, ...]
    std: float

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> LatentScale:
        std = float(values["std"])
        if not std > 0:
            raise ConfigError(f"latent scale: std must be > 0, got {std}")
        return cls(tuple(float(m) for m in values["mean"]), std)

    def to_dict(self) -> dict[str, Any]:
        return {"mean": list(self.mean), "std": self.std}

    def mean_tensor(self, like: torch.Tensor) -> torch.Tensor:
        return torch.tensor(self.mean, dtype=like.dtype, device=like.device)

    def scaled(self, z: torch.Tensor) -> torch.Tensor:
        """VAE latents [N, C] -> diffusion units."""
        return (z - self.mean_tensor(z)) / self.std

    def unscaled(self, x: torch.Tensor) -> torch.Tensor:
        """Diffusion units [N, C] -> VAE latents."""
        return x * self.std + self.mean_tensor(x)
