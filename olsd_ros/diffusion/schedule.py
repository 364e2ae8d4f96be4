"""Noise schedules of Gaussian diffusion: betas, alpha-bar, forward noising, training targets, conversions.

Notation: alpha_bar_t = prod_{s<=t} (1 - beta_s); x_t = sqrt(alpha_bar_t) x0 + sqrt(1 - alpha_bar_t) eps;
v = sqrt(alpha_bar_t) eps - sqrt(1 - alpha_bar_t) x0. Timesteps are 0..T-1; t = -1 denotes the clean sample
(alpha_bar = `final_alpha_cumprod`, 1 by default). `t` is a Python int or a LongTensor [B] matching the
leading dimension of the tensors (for graph node features [N, C], a tensor t must be [N]).
"""

from __future__ import annotations

import math

import torch

BETA_SCHEDULES = ("linear", "scaled_linear", "cosine")
PREDICTION_TYPES = ("epsilon", "sample", "v_prediction")
Timestep = int | torch.Tensor


def make_betas(schedule: str, num_train_timesteps: int, beta_start: float = 1e-4, beta_end: float = 0.02,
               max_beta: float = 0.999) -> torch.Tensor:
    """float64 [T] betas. `cosine` is the Nichol & Dhariwal alpha-bar cosine (s = 0.008), capped at `max_beta`."""
    if schedule == "linear":
        return torch.linspace(beta_start, beta_end, num_train_timesteps, dtype=torch.float64)
    if schedule == "scaled_linear":
        return torch.linspace(beta_start**0.5, beta_end**0.5, num_train_timesteps, dtype=torch.float64) ** 2
    if schedule == "cosine":
        def alpha_bar(u: float) -> float:
            return math.cos((u + 0.008) / 1.008 * math.pi / 2) ** 2
        steps = [(i / num_train_timesteps, (i + 1) / num_train_timesteps) for i in range(num_train_timesteps)]
        return torch.tensor([min(1 - alpha_bar(b) / alpha_bar(a), max_beta) for a, b in steps], dtype=torch.float64)
    raise ValueError(f"unknown beta schedule {schedule!r}; choose one of {BETA_SCHEDULES}")


def check_prediction_type(prediction_type: str) -> str:
    if prediction_type not in PREDICTION_TYPES:
        raise ValueError(f"unknown prediction_type {prediction_type!r}; choose one of {PREDICTION_TYPES}")
    return prediction_type


class NoiseSchedule:
    """A discrete diffusion schedule of `num_train_timesteps` steps; float32 tables, looked up on the data's device."""

    def __init__(self, num_train_timesteps: int = 1000, beta_schedule: str = "linear", beta_start: float = 1e-4,
                 beta_end: float = 0.02, set_alpha_to_one: bool = True) -> None:
        self.num_train_timesteps = num_train_timesteps
        self.beta_schedule, self.beta_start, self.beta_end = beta_schedule, beta_start, beta_end
        self.set_alpha_to_one = set_alpha_to_one
        betas = make_betas(beta_schedule, num_train_timesteps, beta_start, beta_end)
        self.betas = betas.float()  # [T]
        self.alphas_cumprod = torch.cumprod(1.0 - betas, dim=0).float()  # [T]
        self.final_alpha_cumprod = 1.0 if set_alpha_to_one else float(self.alphas_cumprod[0])

        self._tables: dict[tuple[torch.device, torch.dtype], torch.Tensor] = {}

    def table(self, like: torch.Tensor) -> torch.Tensor:
        """alphas_cumprod on `like`'s device and dtype (cached, so CUDA sampling copies it once)."""
        key = (like.device, like.dtype)
        if key not in self._tables:
            self._tables[key] = self.alphas_cumprod.to(device=like.device, dtype=like.dtype)
        return self._tables[key]

    def alpha_bar(self, t: Timestep, like: torch.Tensor) -> torch.Tensor:
        """alpha_bar_t shaped to broadcast against `like` ([] for an int t, [B, 1, ...] for t [B]); t = -1 is clean."""
        table = self.table(like)
        t = torch.as_tensor(t, device=like.device, dtype=torch.long)
        ab = torch.where(t >= 0, table[t.clamp(min=0)], torch.full_like(table[0], self.final_alpha_cumprod))
        return ab.reshape(ab.shape + (1,) * (like.dim() - ab.dim()))

    def snr(self, t: Timestep) -> torch.Tensor:
        """Signal-to-noise ratio alpha_bar / (1 - alpha_bar), float32 of t's shape."""
        ab = self.alpha_bar(t, self.alphas_cumprod[0])
        return ab / (1 - ab)

    def q_sample(self, x0: torch.Tensor, t: Timestep, noise: torch.Tensor) -> torch.Tensor:
        """Forward diffusion: x_t = sqrt(ab) x0 + sqrt(1 - ab) noise, any shape."""
        ab = self.alpha_bar(t, x0)
        return ab.sqrt() * x0 + (1 - ab).sqrt() * noise

    def velocity(self, x0: torch.Tensor, noise: torch.Tensor, t: Timestep) -> torch.Tensor:
        """v = sqrt(ab) noise - sqrt(1 - ab) x0."""
        ab = self.alpha_bar(t, x0)
        return ab.sqrt() * noise - (1 - ab).sqrt() * x0

    def target(self, x0: torch.Tensor, noise: torch.Tensor, t: Timestep, prediction_type: str) -> torch.Tensor:
        """What a model trained for `prediction_type` should output for x_t = q_sample(x0, t, noise)."""
        if check_prediction_type(prediction_type) == "epsilon":
            return noise
        if prediction_type == "sample":
            return x0
        return self.velocity(x0, noise, t)

    def x0_from_eps(self, x_t: torch.Tensor, eps: torch.Tensor, t: Timestep) -> torch.Tensor:
        ab = self.alpha_bar(t, x_t)
        return (x_t - (1 - ab).sqrt() * eps) / ab.sqrt()

    def eps_from_x0(self, x_t: torch.Tensor, x0: torch.Tensor, t: Timestep) -> torch.Tensor:
        ab = self.alpha_bar(t, x_t)
        return (x_t - ab.sqrt() * x0) / (1 - ab).sqrt()

    def x0_eps_from_v(self, x_t: torch.Tensor, v: torch.Tensor, t: Timestep) -> tuple[torch.Tensor, torch.Tensor]:
        ab = self.alpha_bar(t, x_t)
        return ab.sqrt() * x_t - (1 - ab).sqrt() * v, ab.sqrt() * v + (1 - ab).sqrt() * x_t

    def split(self, model_output: torch.Tensor, x_t: torch.Tensor, t: Timestep,
              prediction_type: str) -> tuple[torch.Tensor, torch.Tensor]:
        """(predicted x0, predicted eps) from a model output of `prediction_type`."""
        if check_prediction_type(prediction_type) == "epsilon":
            return self.x0_from_eps(x_t, model_output, t), model_output
        if prediction_type == "sample":
            return model_output, self.eps_from_x0(x_t, model_output, t)
        return self.x0_eps_from_v(x_t, model_output, t)

    def renoise(self, x_prev: torch.Tensor, t_prev: int, t: int, noise: torch.Tensor) -> torch.Tensor:
        """q(x_t | x_{t_prev}) for t > t_prev: sqrt(ab_t / ab_prev) x_prev + sqrt(1 - ab_t / ab_prev) noise."""
        ratio = self.alpha_bar(t, x_prev) / self.alpha_bar(t_prev, x_prev)
        return ratio.sqrt() * x_prev + (1 - ratio).sqrt() * noise
