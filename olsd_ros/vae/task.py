"""The VAE as a trainer task: data, loss (class-weighted CE + split BCE + beta KL) and evaluation."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import asdict, fields
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn
from torch.utils.data import Dataset

from olsd_ros.checkpoint import read_config
from olsd_ros.config import ConfigError
from olsd_ros.data.ssc_dataset import SemanticGridDataset
from olsd_ros.nn import extract_patches, patches_at
from olsd_ros.spec import get_spec
from olsd_ros.taxonomy import IGNORE
from olsd_ros.train.config import TrainConfig
from olsd_ros.vae.evaluate import evaluate_reconstruction
from olsd_ros.vae.model import GraphVAE, VAEConfig
from olsd_ros.vae.pretrained import TRAINING_KEYS, encoder_origin, load_vae

LOSS_DEFAULTS = {"beta": 1e-3, "split_weight": 1.0, "class_weight_power": 0.5, "weight_frames": 16}


def vae_config(spec_name: str, model: dict[str, Any]) -> VAEConfig:
    """VAEConfig from a config's `model` mapping (minus TRAINING_KEYS); patch and classes come from the spec."""
    spec = get_spec(spec_name)
    known = {f.name for f in fields(VAEConfig)} - {"num_classes", "patch"}
    sizes = {k: v for k, v in model.items() if k not in TRAINING_KEYS}
    unknown = sorted(set(sizes) - known)
    if unknown:
        raise ConfigError(f"model: unknown VAE key(s) {unknown}; known: {sorted(known)}")
    return VAEConfig.from_mapping({**sizes, "num_classes": spec.num_classes, "patch": spec.patch})


def class_weights(dataset: SemanticGridDataset, num_classes: int, patch: tuple[int, int, int], frames: int,
                  power: float) -> torch.Tensor:
    """(freq + 1e-4)^-power over the voxels of non-empty patches of the first `frames` items, mean 1 by frequency."""
    counts = np.zeros(num_classes, dtype=np.float64)
    for i in range(min(frames, len(dataset))):
        patches, _, _ = extract_patches(torch.from_numpy(dataset.load(i))[None], patch)
        p = patches.flatten().numpy()
        counts += np.bincount(p[p != IGNORE], minlength=num_classes)[:num_classes]
    freq = counts / max(counts.sum(), 1.0)
    w = (freq + 1e-4) ** -power
    return torch.tensor(w / (w * freq).sum(), dtype=torch.float32)


class VAETask:
    """`olsd train vae`: cfg.data = {root, train_sequences, val_sequences, val_root (default: root),
    crop ([cx, cy] voxels: train on random aligned crops; evaluation uses whole scenes)};
    cfg.model = VAEConfig keys + `loss` (beta, split_weight, class_weight_power, weight_frames) + optionally
    `encoder_from` (a VAE stage dir: its encoder is copied and frozen, only the decoder trains, so the latents of
    every grid stay that VAE's and the latent models trained on them stay valid)."""

    def __init__(self, cfg: TrainConfig) -> None:
        self.cfg = cfg
        self.spec = get_spec(cfg.spec)
        self.vae_cfg = vae_config(cfg.spec, cfg.model)
        self.loss_cfg = {**LOSS_DEFAULTS, **cfg.model.get("loss", {})}
        for key in ("root", "train_sequences", "val_sequences"):
            if key not in cfg.data:
                raise ConfigError(f"data: missing {key!r} (root of sequences/, and lists of sequence names)")
        crop = cfg.data.get("crop")
        self.train_set = SemanticGridDataset(cfg.data["root"], list(cfg.data["train_sequences"]), self.spec,
                                             augment=True, seed=cfg.seed, crop=tuple(crop) if crop else None)
        self.val_set = SemanticGridDataset(cfg.data.get("val_root", cfg.data["root"]),
                                           list(cfg.data["val_sequences"]), self.spec, augment=False)
        self.encoder_from, self.encoder_state = self._frozen_encoder(cfg.model.get("encoder_from"))
        self.weights = class_weights(self.train_set, self.vae_cfg.num_classes, self.vae_cfg.patch,
                                     int(self.loss_cfg["weight_frames"]), float(self.loss_cfg["class_weight_power"]))

    def _frozen_encoder(self, stage_dir: str | None) -> tuple[dict[str, str] | None, dict[str, torch.Tensor]]:
        if stage_dir is None:
            return None, {}
        source = load_vae(stage_dir, "cpu", self.cfg.spec)
        if source.cfg.encoder_sizes() != self.vae_cfg.encoder_sizes():
            raise ConfigError(f"model.encoder_from {stage_dir}: its encoder sizes differ from this config's; the "
                              "decoder trains on that VAE's encoder, so give the model the same sizes (only "
                              "decoder_channels and decoder_patch_hidden may differ)")
        origin = {"dir": str(stage_dir), "vae_sha256": encoder_origin(read_config(stage_dir)),
                  "encoder_sha256": source.encoder_sha256()}
        return origin, source.encoder_state()

    def build_model(self) -> nn.Module:
        model = GraphVAE(self.vae_cfg)
        if self.encoder_from is not None:
            model.load_state_dict(self.encoder_state, strict=False)
            model.freeze_encoder()
        return model

    def datasets(self) -> tuple[Dataset, Dataset]:
        return self.train_set, self.val_set

    def collate(self, items: list[torch.Tensor]) -> torch.Tensor:
        return torch.stack(items)

    def loss(self, model: nn.Module, batch: torch.Tensor, device: torch.device) -> tuple[torch.Tensor, dict]:
        grid = batch.to(device)
        posterior, decoded = model(grid)
        octree = decoded.graphs.octree
        target = patches_at(grid, GraphVAE.patch_coords(octree, decoded.patch_nodes), self.vae_cfg.patch).long()
        ce = F.cross_entropy(decoded.voxel_logits, target, weight=self.weights.to(device), ignore_index=IGNORE)
        split = sum(F.binary_cross_entropy_with_logits(logits, octree.split[d].float())
                    for d, logits in decoded.split_logits.items()) / len(decoded.split_logits)
        kl = posterior.kl()
        loss = ce + float(self.loss_cfg["split_weight"]) * split + float(self.loss_cfg["beta"]) * kl
        return loss, {"ce": ce.item(), "split": split.item(), "kl": kl.item()}

    def evaluate(self, model: nn.Module, batches: Iterator[torch.Tensor], device: torch.device) -> dict[str, float]:
        scores = evaluate_reconstruction(model, batches, device, self.spec.taxonomy.class_names)
        return {k: v for k, v in scores.items() if not k.startswith("iou_") or k == "iou_completion"}

    def model_config(self) -> dict[str, Any]:
        cfg = asdict(self.vae_cfg)
        cfg = {k: list(v) if isinstance(v, tuple) else v for k, v in cfg.items() if v is not None}
        cfg["loss"] = {**self.loss_cfg, "class_weights": [round(float(w), 5) for w in self.weights]}
        if self.encoder_from is not None:
            cfg["encoder_from"] = self.encoder_from
        return cfg

