"""The hit-voxel segmenter: an LMSCNet (olsd_ros.lmscnet.model) whose logits [B, C, X, Y, Z] are read only at the
scan's hit voxels, and only for classes 1..C-1 (the empty class's logit is never trained nor predicted)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from olsd_ros.checkpoint import CONFIG, CheckpointError, describes_weights, load_model
from olsd_ros.config import ConfigError, resolve_device
from olsd_ros.errors import DataFormatError
from olsd_ros.lmscnet.config import LMSCNetConfig
from olsd_ros.lmscnet.model import STAGE as LMSCNET_STAGE
from olsd_ros.lmscnet.model import LMSCNet, dense_labels
from olsd_ros.spec import get_spec
from olsd_ros.taxonomy import IGNORE

STAGE = "segment"


def scored_hits(occupancy: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """bool [B, X, Y, Z]: hit voxels (occupancy True) whose target is a class 1..C-1 (not empty, not IGNORE)."""
    return occupancy & (target != 0) & (target != IGNORE)


def hit_loss(logits: torch.Tensor, occupancy: torch.Tensor, target: torch.Tensor,
             weights: torch.Tensor | None = None) -> torch.Tensor:
    """Cross-entropy over classes 1..C-1 at the scored hit voxels, weighted by `weights` float [C] of the target
    class (None: uniform), normalised by the summed weights; 0 without scored hits.

    logits float [B, C, X, Y, Z]; occupancy bool and target uint8 eval ids [B, X, Y, Z].
    """
    scored = scored_hits(occupancy, target)
    t = target[scored].long()
    nll = F.cross_entropy(logits.movedim(1, -1)[scored][:, 1:], t - 1, reduction="none")
    w = torch.ones_like(nll) if weights is None else weights[t]
    return (w * nll).sum() / w.sum().clamp_min(1e-6)


def best_class(logits: torch.Tensor) -> torch.Tensor:
    """uint8 [...]: the likeliest of classes 1..C-1 of logits [..., C] (a hit is never empty)."""
    return (logits[..., 1:].argmax(-1) + 1).to(torch.uint8)


def hit_labels(logits: torch.Tensor, occupancy: torch.Tensor) -> torch.Tensor:
    """uint8 [B, X, Y, Z]: the argmax of classes 1..C-1 of logits [B, C, X, Y, Z] at hits, 0 elsewhere."""
    return torch.where(occupancy, best_class(logits.movedim(1, -1)), 0).to(torch.uint8)


class Segmenter:
    """A trained segmenter of one spec (`spec`, `num_classes`); `label_hits` labels a scan's occupancy."""

    def __init__(self, net: LMSCNet, config: LMSCNetConfig, spec: str, device: torch.device | str = "cpu") -> None:
        self.device = resolve_device(device) if isinstance(device, str) else device
        self.net = net.to(self.device).eval().requires_grad_(False)
        self.config, self.spec = config, spec

    @property
    def num_classes(self) -> int:
        return self.config.num_classes

    @classmethod
    def from_pretrained(cls, stage_dir: str | Path, device: torch.device | str = "cpu",
                        spec: str | None = None) -> Segmenter:
        """Load `stage_dir` (config.yaml + model.safetensors of `olsd train segment`, or of `olsd train lmscnet`:
        the same network trained to complete, read at the hits; checksum-verified); `spec` checks the preset;
        CheckpointError naming the file when anything does not fit."""
        meta, state = load_model(stage_dir, (STAGE, LMSCNET_STAGE), spec)
        with describes_weights(stage_dir):
            try:
                config = LMSCNetConfig.from_dict({k: v for k, v in meta["model"].items() if k != "class_weights"})
            except ConfigError as exc:
                raise CheckpointError(f"{Path(stage_dir) / CONFIG}: {exc}; restore the config saved with the "
                                      "model") from None
            scene = get_spec(meta["spec"])
            if (scene.grid, scene.num_classes) != (config.grid, config.num_classes):
                raise ValueError(f"grid {config.grid} / {config.num_classes} classes do not match the "
                                 f"{scene.name} spec")
            net = config.build()
            net.load_state_dict(state)
        return cls(net, config, scene.name, device)

    def _occupancy(self, occupancy: np.ndarray) -> torch.Tensor:
        """bool [1, X, Y, Z] on the device; DataFormatError unless occupancy is the spec's grid."""
        occupancy = np.asarray(occupancy)
        if occupancy.shape != self.config.grid:
            raise DataFormatError(f"occupancy: expected the {self.spec} grid {self.config.grid}, got "
                                  f"{occupancy.shape}")
        return torch.from_numpy(np.ascontiguousarray(occupancy, dtype=bool))[None].to(self.device)

    @torch.inference_mode()
    def label_and_complete(self, occupancy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(label_hits's labels, the network's own completion: uint8 [X, Y, Z] argmax over every class, empty
        included) of occupancy bool [X, Y, Z], from one dense pass (for a front end trained to complete, the
        LMSCNet-style baseline's network)."""
        occ = self._occupancy(occupancy)
        features, classify = self.net.voxel_features(occ), self.net.head.classifier  # [1, X, Y, Z, F]
        hits = torch.zeros_like(occ, dtype=torch.uint8)
        hits[occ] = best_class(classify(features[occ]))
        return hits[0].cpu().numpy(), dense_labels(classify, features)[0].cpu().numpy()

    @torch.inference_mode()
    def label_hits(self, occupancy: np.ndarray) -> np.ndarray:
        """uint8 [X, Y, Z] learning ids at the hits of occupancy bool [X, Y, Z] (the spec's grid), 0 elsewhere."""
        occ = self._occupancy(occupancy)
        out = torch.zeros_like(occ, dtype=torch.uint8)
        out[occ] = best_class(self.net.voxel_logits(occ, occ))  # = hit_labels's
        return out[0].cpu().numpy()
