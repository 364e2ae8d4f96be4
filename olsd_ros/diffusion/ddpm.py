"""DDPM (Ho et al. 2020): the ancestral reverse step with the fixed-small (posterior) variance."""

from __future__ import annotations

import torch

from olsd_ros.diffusion.noise import randn
from olsd_ros.diffusion.schedule import NoiseSchedule


def ddpm_step(model_output: torch.Tensor, t: int, t_prev: int, x_t: torch.Tensor, schedule: NoiseSchedule,
              prediction_type: str = "epsilon", generator: torch.Generator | None = None,
              clip: float | None = None, noise: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
    """Sample x_{t_prev} ~ q(x_{t_prev} | x_t, x0_pred) (t_prev = -1: clean; strided t_prev < t - 1 allowed).

    Returns (x_prev, predicted x0). Noise is drawn only when t_prev >= 0 (the posterior variance is 0 at the end).
    """
    x0, _ = schedule.split(model_output, x_t, t, prediction_type)
    if clip is not None:
        x0 = x0.clamp(-clip, clip)
    ab_t = schedule.alpha_bar(t, x_t)
    ab_prev = schedule.alpha_bar(t_prev, x_t) if t_prev >= 0 else torch.ones_like(ab_t)
    alpha_t = ab_t / ab_prev
    beta_t = 1 - alpha_t
    mean = (ab_prev.sqrt() * beta_t * x0 + alpha_t.sqrt() * (1 - ab_prev) * x_t) / (1 - ab_t)
    if t_prev < 0:
        return mean, x0
    noise = randn(x_t.shape, generator, x_t.device, x_t.dtype) if noise is None else noise
    variance = ((1 - ab_prev) / (1 - ab_t) * beta_t).clamp(min=1e-20)
    return mean + variance.sqrt() * noise, x0
