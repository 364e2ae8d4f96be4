"""Inference with a trained structure-diffusion model: unconditional generation and scan completion."""

from __future__ import annotations

from pathlib import Path

import torch

from olsd_ros.diffusion import ModelFn, RePaint, masked_sample, sample
from olsd_ros.structure.config import StructureConfig
from olsd_ros.structure.unet import StructureUNet
from olsd_ros.train.checkpoint import load_model

STAGE = "structure"


def as_model_fn(unet: torch.nn.Module) -> ModelFn:
    """Wrap a network taking (x [B, ...], t [B]) as a sampler model `model_fn(x, t: int)`."""
    return lambda x, t: unet(x, torch.full((x.shape[0],), t, device=x.device, dtype=torch.long))


class StructureModel:
    """A StructureUNet with its schedule; outputs are bool split grids [B, X, Y, Z] (x0 > 0)."""

    def __init__(self, unet: StructureUNet, config: StructureConfig, device: torch.device | str = "cpu",
                 spec: str | None = None) -> None:
        self.device = torch.device(device)
        self.unet = unet.to(self.device).eval().requires_grad_(False)
        self.config, self.spec = config, spec
        self.schedule = config.build_schedule()

    @classmethod
    def from_pretrained(cls, stage_dir: str | Path, device: torch.device | str = "cpu",
                        spec: str | None = None) -> StructureModel:
        """Load `stage_dir` (config.yaml + model.safetensors, checksum-verified); `spec` checks the preset."""
        meta, state = load_model(stage_dir, STAGE, spec)
        config = StructureConfig.from_dict(meta["model"])
        unet = config.build_unet()
        unet.load_state_dict(state)
        return cls(unet, config, device, meta.get("spec"))

    @property
    def shape(self) -> tuple[int, ...]:
        return (1, *self.config.coarse)

    @torch.inference_mode()
    def generate(self, batch: int = 1, steps: int = 20, generator: torch.Generator | None = None, eta: float = 0.0,
                 progress: bool = False) -> torch.Tensor:
        """bool [batch, X, Y, Z]: unconditional split grids from `steps` DDIM steps."""
        c = self.config
        x = sample(as_model_fn(self.unet), (batch, *self.shape), self.schedule, steps, c.prediction_type, "ddim", eta,
                   c.spacing, c.clip, generator, self.device, progress=progress)
        return x[:, 0] > 0

    @torch.inference_mode()
    def complete(self, x_ref: torch.Tensor, mask: torch.Tensor, steps: int = 20, repaint: RePaint | None = None,
                 generator: torch.Generator | None = None, batch: int | None = None, eta: float = 0.0,
                 progress: bool = False) -> torch.Tensor:
        """bool [B, X, Y, Z] completing x_ref [b, 1, X, Y, Z] (+-1) where mask [b, 1, X, Y, Z] == 1 is known.

        Known cells keep their reference value exactly; B = `batch` samples (default b) share the reference.
        """
        c = self.config
        x_ref, mask = x_ref.to(self.device, torch.float32), mask.to(self.device)
        shape = (batch or x_ref.shape[0], *self.shape)
        x = masked_sample(as_model_fn(self.unet), x_ref, mask, self.schedule, steps, c.prediction_type, "ddim", eta,
                          c.spacing, c.clip, repaint, shape, generator, progress)
        return x[:, 0] > 0
