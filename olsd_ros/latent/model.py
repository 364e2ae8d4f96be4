"""Inference with a trained latent-diffusion model: generation and completion of node latents on a structure.

Inputs are the OctreeGraphs of stage 1's structure (any octree of depth >= 5; the graphs the U-Net needs are
built if missing); outputs are latents [N5, C] in VAE units on the rows of its depth-5 graph, for
`GraphVAE.decode(z, graphs, known_depth=5)`.
"""

from __future__ import annotations

from pathlib import Path

import torch

from olsd_ros.checkpoint import CheckpointError, load_model, read_config
from olsd_ros.diffusion import ModelFn, RePaint
from olsd_ros.latent.condition import node_condition
from olsd_ros.latent.config import LatentConfig, LatentScale
from olsd_ros.latent.graphs import LATENT_DEPTH, graphs_to, unet_graphs
from olsd_ros.latent.unet import LatentUNet
from olsd_ros.octree.graphs import OctreeGraphs
from olsd_ros.vae.pretrained import encoder_origin

STAGE = "latent"


def as_model_fn(unet: torch.nn.Module, graphs: OctreeGraphs, cond: torch.Tensor | None = None) -> ModelFn:
    """Wrap a LatentUNet on fixed graphs (and node condition cond [N5, K] or None) as a sampler model
    `model_fn(x [N5, C], t: int)`."""
    b = graphs.octree.batch_size
    return lambda x, t: unet(x, torch.full((b,), t, device=x.device, dtype=torch.long), graphs, cond)


def split_model_config(model: dict) -> tuple[LatentConfig, LatentScale, str | None]:
    """A checkpoint's `model` mapping -> (config, scale, VAE checksum)."""
    values = {k: v for k, v in model.items() if k not in ("scale", "vae_sha256", "eval")}
    return LatentConfig.from_dict(values), LatentScale.from_dict(model["scale"]), model.get("vae_sha256")


class LatentModel:
    """A LatentUNet with its sampler (built once from the config) and latent scale; the VAE it was trained for is
    `vae_sha256`."""

    def __init__(self, unet: LatentUNet, config: LatentConfig, scale: LatentScale, vae_sha256: str | None = None,
                 device: torch.device | str = "cpu", spec: str | None = None) -> None:
        self.device = torch.device(device)
        self.unet = unet.to(self.device).eval().requires_grad_(False)
        self.config, self.scale, self.vae_sha256, self.spec = config, scale, vae_sha256, spec
        self.sampler = config.build_sampler()

    @classmethod
    def from_pretrained(cls, stage_dir: str | Path, device: torch.device | str = "cpu",
                        spec: str | None = None) -> LatentModel:
        """Load `stage_dir` (config.yaml + model.safetensors, checksum-verified); `spec` checks the preset."""
        meta, state = load_model(stage_dir, STAGE, spec)
        try:
            config, scale, vae_sha256 = split_model_config(meta["model"])
            unet = config.build_unet()
            unet.load_state_dict(state)
        except (KeyError, TypeError, RuntimeError) as exc:
            raise CheckpointError(f"{Path(stage_dir) / 'config.yaml'}: does not describe these weights ({exc})") \
                from None
        return cls(unet, config, scale, vae_sha256, device, meta.get("spec"))

    def check_vae(self, vae_dir: str | Path) -> None:
        """CheckpointError unless the VAE of `vae_dir` is the one this model's latents come from, or a VAE that kept
        its encoder (vae/pretrained.py `encoder_origin`)."""
        config = read_config(vae_dir)
        sha = config.get("weights", {}).get("sha256")
        if self.vae_sha256 is not None and self.vae_sha256 not in (sha, encoder_origin(config)):
            raise CheckpointError(f"{vae_dir}: VAE {str(sha)[:12]}... neither is nor keeps the encoder of the VAE "
                                  f"this latent model was trained on ({self.vae_sha256[:12]}...)")

    def _graphs(self, graphs: OctreeGraphs) -> OctreeGraphs:
        return unet_graphs(graphs_to(graphs, self.device), self.unet.lowest_depth)

    def _shape(self, graphs: OctreeGraphs) -> tuple[int, int]:
        return graphs.graphs[LATENT_DEPTH].num_nodes, self.config.latent_dim

    @property
    def conditional(self) -> bool:
        """True when the model takes the scan's node condition (olsd_ros.latent.condition)."""
        return self.config.cond_channels > 0

    def _condition(self, graphs: OctreeGraphs, cells: torch.Tensor | None) -> torch.Tensor | None:
        if cells is None:
            return None
        if not self.conditional:
            raise ValueError("this latent model is not scan-conditioned (cond_channels 0); pass cells=None")
        return node_condition(graphs, cells.to(self.device, torch.float32))

    @torch.inference_mode()
    def generate(self, graphs: OctreeGraphs, steps: int = 20, generator: torch.Generator | None = None,
                 eta: float = 0.0, progress: bool = False, cells: torch.Tensor | None = None) -> torch.Tensor:
        """Latents float32 [N5, C] (VAE units) for the depth-5 graph of `graphs`, from `steps` DDIM steps;
        cells: the scans' condition float [B, K, cx, cy, cz] of a conditional model (None: unconditional)."""
        graphs = self._graphs(graphs)
        model_fn = as_model_fn(self.unet, graphs, self._condition(graphs, cells))
        x = self.sampler.with_eta(eta).sample(model_fn, self._shape(graphs), steps, generator, self.device, progress)
        return self.scale.unscaled(x)

    @torch.inference_mode()
    def complete(self, graphs: OctreeGraphs, x_ref: torch.Tensor, mask: torch.Tensor, steps: int = 20,
                 repaint: RePaint | None = None, generator: torch.Generator | None = None, eta: float = 0.0,
                 progress: bool = False, cells: torch.Tensor | None = None) -> torch.Tensor:
        """Latents [N5, C] (VAE units) with the rows mask [N5, 1] == 1 anchored to x_ref [N5, C] (VAE units).

        Postconditioned blending at every step (optionally RePaint); masked rows come out exactly x_ref. cells:
        as in `generate` (a learned condition on top of the blending).
        """
        graphs = self._graphs(graphs)
        shape = self._shape(graphs)
        if tuple(x_ref.shape) != shape or tuple(mask.shape) != (shape[0], 1):
            raise ValueError(f"x_ref {tuple(x_ref.shape)} / mask {tuple(mask.shape)}: expected {shape} / "
                             f"({shape[0]}, 1) for this graph")
        x_ref, mask = x_ref.to(self.device, torch.float32), mask.to(self.device)
        model_fn = as_model_fn(self.unet, graphs, self._condition(graphs, cells))
        sampler = self.sampler.with_eta(eta)
        x = sampler.masked(model_fn, self.scale.scaled(x_ref), mask, steps, repaint, shape, generator, progress)
        return torch.where(mask > 0, x_ref, self.scale.unscaled(x))
