"""How a completion samples (`SamplingOptions`): light, so the node and the CLI can build it without torch."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from olsd_ros.errors import OlsdError
from olsd_ros.models_dir import (
    COMPLETION_CONDITIONING,
    COMPLETION_MASK_MODE,
    COMPLETION_MIN_SEEN,
    COMPLETION_STEPS,
    MASK_MODES,
)

if TYPE_CHECKING:
    from olsd_ros.diffusion import RePaint


@dataclass(frozen=True)
class SamplingOptions:
    """How a completion samples: DDIM steps per stage (0: the model dir's default), what the scan pins
    (mask_mode), RePaint, seed, samples (num_samples > 1: per-voxel disagreement as uncertainty), the
    conditioning of both stages (and the guidance scale of a learned one), and min_seen of the latent blending."""

    structure_steps: int = COMPLETION_STEPS
    latent_steps: int = COMPLETION_STEPS
    mask_mode: str = COMPLETION_MASK_MODE
    repaint: RePaint | None = None
    seed: int = 0
    num_samples: int = 1
    conditioning: str = COMPLETION_CONDITIONING
    guidance: float = 1.0
    min_seen: float = COMPLETION_MIN_SEEN

    def __post_init__(self) -> None:
        if self.mask_mode not in MASK_MODES:
            raise OlsdError(f"unknown mask mode {self.mask_mode!r}; choose one of {MASK_MODES}")
        if self.structure_steps < 0 or self.latent_steps < 0 or self.num_samples < 1:
            raise OlsdError(f"steps must be >= 0 (0: the model dir's default) and num_samples >= 1, got "
                            f"{self.structure_steps} / {self.latent_steps} steps and {self.num_samples} samples")


DEFAULT_OPTIONS = SamplingOptions()
"""The shipped setting (the node's defaults)."""
