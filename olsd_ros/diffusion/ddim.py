"""DDIM (Song et al. 2021): strided timesteps and the generalized (eta) reverse step."""

from __future__ import annotations

import torch

from olsd_ros.diffusion.noise import randn
from olsd_ros.diffusion.schedule import NoiseSchedule

SPACINGS = ("leading", "trailing", "linspace")


def ddim_timesteps(num_train_timesteps: int, num_steps: int, spacing: str = "leading") -> torch.Tensor:
    """Descending int64 [num_steps] timesteps in 0..T-1 (spacings of Lin et al. 2024, Table 2).

    leading: 0, r, 2r, ... with r = T // n (never reaches T-1); trailing: round(T - k T/n) - 1, starting at T-1;
    linspace: round(linspace(0, T-1, n)).
    """
    if not 1 <= num_steps <= num_train_timesteps:
        raise ValueError(f"num_steps must be in 1..{num_train_timesteps}, got {num_steps}")
    if spacing == "leading":
        steps = torch.arange(num_steps, dtype=torch.float64) * (num_train_timesteps // num_steps)
    elif spacing == "trailing":
        steps = torch.arange(num_train_timesteps, 0, -num_train_timesteps / num_steps, dtype=torch.float64)
        return (torch.round(steps) - 1).long()
    elif spacing == "linspace":
        steps = torch.linspace(0, num_train_timesteps - 1, num_steps, dtype=torch.float64)
    else:
        raise ValueError(f"unknown timestep spacing {spacing!r}; choose one of {SPACINGS}")
    return torch.round(steps).long().flip(0)


def ddim_step(model_output: torch.Tensor, t: int, t_prev: int, x_t: torch.Tensor, schedule: NoiseSchedule,
              prediction_type: str = "epsilon", eta: float = 0.0, generator: torch.Generator | None = None,
              clip: float | None = None, noise: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
    """One DDIM step x_t -> x_{t_prev} (t_prev = -1: the clean sample); returns (x_prev, predicted x0).

    eta = 0 is deterministic; eta = 1 has the DDPM posterior variance. `clip` clamps the predicted x0 to
    [-clip, clip] (eps is not re-derived, as in diffusers). `noise` (x_t's shape) overrides the generator.
    """
    x0, eps = schedule.split(model_output, x_t, t, prediction_type)
    if clip is not None:
        x0 = x0.clamp(-clip, clip)
    ab_t, ab_prev = schedule.alpha_bar(t, x_t), schedule.alpha_bar(t_prev, x_t)
    std = eta * ((1 - ab_prev) / (1 - ab_t) * (1 - ab_t / ab_prev)).sqrt()
    x_prev = ab_prev.sqrt() * x0 + (1 - ab_prev - std**2).sqrt() * eps
    if eta > 0:
        noise = randn(x_t.shape, generator, x_t.device, x_t.dtype) if noise is None else noise
        x_prev = x_prev + std * noise
    return x_prev, x0
