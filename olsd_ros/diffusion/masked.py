"""Postconditioned blending (the paper's completion) with optional RePaint resampling (Lugmayr et al. 2022).

After every move of the reverse walk the known region is replaced by the reference forward-noised to the
current timestep with fresh noise: x = m * q(x_t | x_ref) + (1 - m) * x. At the end (t = -1) the known region
is x_ref itself, exactly. The mask broadcasts against the sample, so dense grids [B, C, X, Y, Z] with masks
[B or 1, 1, X, Y, Z] and graph node features [N, C] with masks [N, 1] work alike.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch

from olsd_ros.diffusion.ddim import ddim_timesteps
from olsd_ros.diffusion.noise import fork_generator, randn
from olsd_ros.diffusion.sampling import Blend, ModelFn, make_stepper, run_levels
from olsd_ros.diffusion.schedule import NoiseSchedule


@dataclass(frozen=True)
class RePaint:
    """Resampling: every `jump_length` levels, go back up `jump_length` levels, `jump_n_sample - 1` times."""

    jump_length: int = 10
    jump_n_sample: int = 2

    def __post_init__(self) -> None:
        if self.jump_length < 1 or self.jump_n_sample < 1:
            raise ValueError(f"RePaint needs jump_length >= 1 and jump_n_sample >= 1, got {self}")


def repaint_levels(num_steps: int, repaint: RePaint | None = None) -> list[int]:
    """The level walk from num_steps - 1 (pure noise) down to -1 (clean), with RePaint's jumps back up.

    Jump points are levels 0, L, 2L, ... below num_steps - L (L = jump_length); each is revisited
    jump_n_sample - 1 times, so there are num_steps + L * (jump_n_sample - 1) * #jump points reverse steps.
    """
    if repaint is None:
        return list(range(num_steps - 1, -2, -1))
    length = repaint.jump_length
    jumps = dict.fromkeys(range(0, num_steps - length, length), repaint.jump_n_sample - 1)
    level, levels = num_steps - 1, [num_steps - 1]
    while level >= 0:
        level -= 1
        levels.append(level)
        if jumps.get(level, 0) > 0:
            jumps[level] -= 1
            levels.extend(range(level + 1, level + length + 1))
            level += length
    return levels


def make_blend(x_ref: torch.Tensor, mask: torch.Tensor, schedule: NoiseSchedule, shape: Sequence[int],
               generator: torch.Generator | None) -> Blend:
    """`blend(x, t)`: x with the masked region set to q(x_t | x_ref) (fresh noise from `generator`), x_ref at t<0."""
    x_ref = x_ref.expand(tuple(shape))
    keep = mask.to(x_ref.dtype)

    def blend(x: torch.Tensor, t: int) -> torch.Tensor:
        ref_t = x_ref if t < 0 else schedule.q_sample(x_ref, t, randn(x.shape, generator, x.device, x.dtype))
        return x * (1 - keep) + ref_t * keep

    return blend


def masked_sample(model_fn: ModelFn, x_ref: torch.Tensor, mask: torch.Tensor, schedule: NoiseSchedule,
                  steps: int = 50, prediction_type: str = "epsilon", method: str = "ddim", eta: float = 0.0,
                  spacing: str = "trailing", clip: float | None = None, repaint: RePaint | None = None,
                  shape: Sequence[int] | None = None, generator: torch.Generator | None = None,
                  progress: bool = False) -> torch.Tensor:
    """Sample with the region mask == 1 anchored to x_ref (both broadcast to `shape`, default x_ref.shape).

    The trajectory draws from `generator` exactly as `sample` does (the reference noise comes from a fork), so
    with an all-zero mask and no RePaint the result equals `sample(...)` for the same generator seed.
    """
    shape = tuple(x_ref.shape if shape is None else shape)
    timesteps = ddim_timesteps(schedule.num_train_timesteps, steps, spacing)
    blend = make_blend(x_ref, mask.to(x_ref.device), schedule, shape, fork_generator(generator))
    x = blend(randn(shape, generator, x_ref.device, x_ref.dtype), int(timesteps[0]))
    stepper = make_stepper(schedule, prediction_type, method, eta, clip)
    return run_levels(model_fn, x, timesteps, repaint_levels(steps, repaint), schedule, stepper, generator,
                      blend, progress)
