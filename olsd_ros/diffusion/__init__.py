"""Model-agnostic Gaussian diffusion: noise schedules, DDPM/DDIM steps, sampling loops and the masked
(postconditioned blending, RePaint) sampler. Pure torch; any tensor shape (dense grids [B, C, X, Y, Z]
and graph node features [N, C] alike); every random draw takes an explicit `torch.Generator`.
"""

from olsd_ros.diffusion.ddim import ddim_step, ddim_timesteps
from olsd_ros.diffusion.ddpm import ddpm_step
from olsd_ros.diffusion.masked import RePaint, masked_sample, repaint_levels
from olsd_ros.diffusion.noise import fork_generator, randn
from olsd_ros.diffusion.sampler import Sampler
from olsd_ros.diffusion.sampling import ModelFn, make_stepper, sample
from olsd_ros.diffusion.schedule import BETA_SCHEDULES, PREDICTION_TYPES, NoiseSchedule

__all__ = [
    "BETA_SCHEDULES", "PREDICTION_TYPES", "ModelFn", "NoiseSchedule", "RePaint", "Sampler", "ddim_step",
    "ddim_timesteps",
    "ddpm_step", "fork_generator", "make_stepper", "masked_sample", "randn", "repaint_levels", "sample",
]
