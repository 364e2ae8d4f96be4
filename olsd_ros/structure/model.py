"""Inference with a trained structure-diffusion model: unconditional generation and scan completion."""

from __future__ import annotations

from pathlib import Path

import torch

from olsd_ros.checkpoint import load_model
from olsd_ros.diffusion import ModelFn, RePaint
from olsd_ros.structure.config import StructureConfig
from olsd_ros.structure.unet import StructureUNet

STAGE = "structure"


def as_model_fn(unet: torch.nn.Module, cond: torch.Tensor | None = None, guidance: float = 1.0) -> ModelFn:
    """Wrap a network taking (x [B, ...], t [B], cond) as a sampler model `model_fn(x, t: int)`.

    cond [b, K, ...] (b = 1 or B) is the condition; guidance w != 1 is classifier-free guidance,
    out = out(uncond) + w * (out(cond) - out(uncond)), two network calls per step.
    """
    def model_fn(x: torch.Tensor, t: int) -> torch.Tensor:
        tt = torch.full((x.shape[0],), t, device=x.device, dtype=torch.long)
        if cond is None:
            return unet(x, tt)
        c = cond.expand(x.shape[0], *cond.shape[1:])
        out = unet(x, tt, c)
        if guidance == 1.0:
            return out
        uncond = unet(x, tt)
        return uncond + guidance * (out - uncond)

    return model_fn


class StructureModel:
    """A StructureUNet with its sampler (built once from the config); outputs are bool split grids [B, X, Y, Z]
    (x0 > 0)."""

    def __init__(self, unet: StructureUNet, config: StructureConfig, device: torch.device | str = "cpu",
                 spec: str | None = None) -> None:
        self.device = torch.device(device)
        self.unet = unet.to(self.device).eval().requires_grad_(False)
        self.config, self.spec = config, spec
        self.sampler = config.build_sampler()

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
        x = self.sampler.with_eta(eta).sample(as_model_fn(self.unet), (batch, *self.shape), steps, generator,
                                                  self.device, progress)
        return x[:, 0] > 0

    @property
    def conditional(self) -> bool:
        return self.config.conditional

    @torch.inference_mode()
    def complete(self, x_ref: torch.Tensor | None, mask: torch.Tensor | None, steps: int = 20,
                 repaint: RePaint | None = None, generator: torch.Generator | None = None, batch: int | None = None,
                 eta: float = 0.0, progress: bool = False, cond: torch.Tensor | None = None,
                 guidance: float = 1.0) -> torch.Tensor:
        """bool [B, X, Y, Z] completing a scan: blended with x_ref [b, 1, X, Y, Z] (+-1) where mask == 1 (if
        given), and / or conditioned on the scan features cond [b, K, X, Y, Z] (a conditional model only).

        Known cells keep their reference value exactly; B = `batch` samples (default b) share the reference.
        """
        if cond is not None and not self.conditional:
            raise ValueError("this structure model was trained without scan conditioning; use blending")
        if cond is None and mask is None:
            raise ValueError("structure completion needs a blend mask, a scan condition or both")
        if cond is not None:
            cond = cond.to(self.device, torch.float32)
        model_fn = as_model_fn(self.unet, cond, guidance)
        b = (x_ref if x_ref is not None else cond).shape[0]
        shape = (batch or b, *self.shape)
        sampler = self.sampler.with_eta(eta)
        if mask is None:
            x = sampler.sample(model_fn, shape, steps, generator, self.device, progress)
        else:
            x_ref, mask = x_ref.to(self.device, torch.float32), mask.to(self.device)
            x = sampler.masked(model_fn, x_ref, mask, steps, repaint, shape, generator, progress)
        return x[:, 0] > 0
