"""A sampler built once per model (diffusers style): the noise schedule and the step rule live on the object, the
call takes the model, the shape (or reference and mask), the step count and the generator."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import torch

from olsd_ros.diffusion.masked import RePaint, masked_sample
from olsd_ros.diffusion.sampling import ModelFn, sample
from olsd_ros.diffusion.schedule import NoiseSchedule, check_prediction_type


@dataclass(frozen=True)
class Sampler:
    """DDIM (eta) or DDPM sampling of a model predicting `prediction_type` on `schedule`, timesteps spaced by
    `spacing`, the predicted x0 clamped to +-clip (None: off)."""

    schedule: NoiseSchedule
    prediction_type: str = "epsilon"
    method: str = "ddim"
    eta: float = 0.0
    spacing: str = "trailing"
    clip: float | None = None

    def __post_init__(self) -> None:
        check_prediction_type(self.prediction_type)

    def with_eta(self, eta: float) -> Sampler:
        """This sampler with DDIM stochasticity `eta` (itself when it has it already)."""
        return self if eta == self.eta else replace(self, eta=eta)

    def sample(self, model_fn: ModelFn, shape: Sequence[int], steps: int,
               generator: torch.Generator | None = None, device: torch.device | str = "cpu",
               progress: bool = False) -> torch.Tensor:
        """A sample of `shape` from pure noise in `steps` reverse steps (the clean x0 estimate)."""
        return sample(model_fn, shape, self.schedule, steps, prediction_type=self.prediction_type, method=self.method,
                      eta=self.eta, spacing=self.spacing, clip=self.clip, generator=generator, device=device,
                      progress=progress)

    def masked(self, model_fn: ModelFn, x_ref: torch.Tensor, mask: torch.Tensor, steps: int,
               repaint: RePaint | None = None, shape: Sequence[int] | None = None,
               generator: torch.Generator | None = None, progress: bool = False) -> torch.Tensor:
        """A sample with the region mask == 1 anchored to x_ref (postconditioned blending, optional RePaint)."""
        return masked_sample(model_fn, x_ref, mask, self.schedule, steps, prediction_type=self.prediction_type,
                             method=self.method, eta=self.eta, spacing=self.spacing, clip=self.clip, repaint=repaint,
                             shape=shape, generator=generator, progress=progress)
