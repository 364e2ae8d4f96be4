"""Loading a trained VAE from its stage directory (safetensors + config.yaml, checksum verified)."""

from __future__ import annotations

from pathlib import Path

import torch

from olsd_ros.checkpoint import CheckpointError, load_model
from olsd_ros.vae.model import GraphVAE, VAEConfig


def load_vae(stage_dir: str | Path, device: str | torch.device = "cpu", spec_name: str | None = None) -> GraphVAE:
    """The GraphVAE of `stage_dir` in eval mode on `device`; CheckpointError naming the file otherwise."""
    config, state = load_model(stage_dir, "vae", spec_name)
    sizes = {k: v for k, v in config["model"].items() if k != "loss"}
    try:
        cfg = VAEConfig(**{**sizes, "patch": tuple(sizes["patch"]), "channels": tuple(sizes["channels"])})
        model = GraphVAE(cfg)
        model.load_state_dict(state)
    except (TypeError, KeyError, RuntimeError) as exc:
        raise CheckpointError(f"{Path(stage_dir) / 'config.yaml'}: does not describe these weights ({exc})") from None
    return model.to(device).eval()
