"""The reverse-diffusion loop shared by unconditional and masked sampling, for any model and tensor shape.

A model is a callable `model_fn(x_t, t) -> output` with output shaped like x_t and `t` a Python int (the same
timestep for the whole batch; the caller's wrapper turns it into whatever tensor its network takes).
The loop walks a sequence of *levels*: level l in -1..S-1 holds the sample at timestep `timesteps[S-1-l]`
(level -1 is the clean sample). Going down a level is a reverse step (one model call); going up re-noises
(RePaint's resampling).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import torch
from tqdm import tqdm

from olsd_ros.diffusion.ddim import ddim_step, ddim_timesteps
from olsd_ros.diffusion.ddpm import ddpm_step
from olsd_ros.diffusion.noise import randn
from olsd_ros.diffusion.schedule import NoiseSchedule, check_prediction_type

ModelFn = Callable[[torch.Tensor, int], torch.Tensor]
Stepper = Callable[[torch.Tensor, int, int, torch.Tensor, "torch.Generator | None"], torch.Tensor]
Blend = Callable[[torch.Tensor, int], torch.Tensor]
METHODS = ("ddim", "ddpm")


def make_stepper(schedule: NoiseSchedule, prediction_type: str = "epsilon", method: str = "ddim", eta: float = 0.0,
                 clip: float | None = None) -> Stepper:
    """A reverse step `(model_output, t, t_prev, x_t, generator) -> x_prev` of `method` (ddim with eta, or ddpm)."""
    check_prediction_type(prediction_type)
    if method == "ddim":
        return lambda out, t, t_prev, x, g: ddim_step(out, t, t_prev, x, schedule, prediction_type, eta, g, clip)[0]
    if method == "ddpm":
        return lambda out, t, t_prev, x, g: ddpm_step(out, t, t_prev, x, schedule, prediction_type, g, clip)[0]
    raise ValueError(f"unknown sampling method {method!r}; choose one of {METHODS}")


def run_levels(model_fn: ModelFn, x: torch.Tensor, timesteps: torch.Tensor, levels: Sequence[int],
               schedule: NoiseSchedule, stepper: Stepper, generator: torch.Generator | None = None,
               blend: Blend | None = None, progress: bool = False) -> torch.Tensor:
    """Walk `levels` from x (the sample at level levels[0]); `blend(x, t)` is applied after every move."""
    num = len(timesteps)
    times = [int(t) for t in timesteps]

    def time_of(level: int) -> int:
        return times[num - 1 - level] if level >= 0 else -1

    moves = list(zip(levels[:-1], levels[1:], strict=True))
    for a, b in tqdm(moves, desc="diffusion", disable=not progress, leave=False):
        t_a, t_b = time_of(a), time_of(b)
        if b < a:
            x = stepper(model_fn(x, t_a), t_a, t_b, x, generator)
        else:
            x = schedule.renoise(x, t_a, t_b, randn(x.shape, generator, x.device, x.dtype))
        if blend is not None:
            x = blend(x, t_b)
    return x


def sample(model_fn: ModelFn, shape: Sequence[int], schedule: NoiseSchedule, steps: int = 50,
           prediction_type: str = "epsilon", method: str = "ddim", eta: float = 0.0, spacing: str = "trailing",
           clip: float | None = None, generator: torch.Generator | None = None,
           device: torch.device | str = "cpu", dtype: torch.dtype = torch.float32, progress: bool = False
           ) -> torch.Tensor:
    """Unconditional sample of `shape` from pure noise in `steps` reverse steps; returns the clean x0 estimate."""
    timesteps = ddim_timesteps(schedule.num_train_timesteps, steps, spacing)
    x = randn(tuple(shape), generator, device, dtype)
    stepper = make_stepper(schedule, prediction_type, method, eta, clip)
    return run_levels(model_fn, x, timesteps, list(range(steps - 1, -2, -1)), schedule, stepper, generator,
                      progress=progress)
