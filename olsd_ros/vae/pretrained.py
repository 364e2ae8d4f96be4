"""Loading a trained VAE from its stage directory (safetensors + config.yaml, checksum verified).

A VAE trained with a frozen encoder (`model.encoder_from` of its training config) records the encoder's origin:
`encoder_from: {dir, vae_sha256, encoder_sha256}`, the weights checksum of the VAE whose encoder it kept and the
checksum of the encoder tensors (verified on load). It encodes every grid to the same latents as that VAE, so
latent models trained on that VAE accept it (`encoder_origin`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch

from olsd_ros.checkpoint import CheckpointError, load_model
from olsd_ros.vae.model import GraphVAE, VAEConfig

TRAINING_KEYS = ("loss", "encoder_from")
"""Keys of a VAE config's `model` mapping that describe its training, not its sizes."""


def encoder_origin(config: dict[str, Any]) -> str:
    """The weights sha256 of the VAE whose encoder the VAE of `config` (a config.yaml mapping) carries: its own,
    or the one its frozen encoder came from."""
    origin = (config.get("model", {}) or {}).get("encoder_from")
    return str(origin["vae_sha256"]) if origin else str(config["weights"]["sha256"])


def load_vae(stage_dir: str | Path, device: str | torch.device = "cpu", spec_name: str | None = None) -> GraphVAE:
    """The GraphVAE of `stage_dir` in eval mode on `device`; CheckpointError naming the file otherwise."""
    config, state = load_model(stage_dir, "vae", spec_name)
    where = Path(stage_dir) / "config.yaml"
    sizes = {k: v for k, v in config["model"].items() if k not in TRAINING_KEYS}
    try:
        cfg = VAEConfig.from_mapping(sizes)
        model = GraphVAE(cfg)
        model.load_state_dict(state)
    except (TypeError, KeyError, RuntimeError) as exc:
        raise CheckpointError(f"{where}: does not describe these weights ({exc})") from None
    origin = config["model"].get("encoder_from")
    if origin and model.encoder_sha256() != origin.get("encoder_sha256"):
        raise CheckpointError(f"{where}: its encoder weights are not those of the VAE named in encoder_from "
                              f"({str(origin.get('vae_sha256'))[:12]}...); retrain it or restore the file")
    return model.to(device).eval()
