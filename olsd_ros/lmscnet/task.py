"""The LMSCNet baseline's training task for the shared Trainer (`olsd train lmscnet --config ...`).

Data: the scans of the ground-truth frames, voxelized, against their voxel labels (see dataset.py).
Loss: cross-entropy over every scored voxel (255 skipped) with LMSCNet's class weights 1 / ln(count + e),
counts over the training targets. Evaluation: the official completion IoU / mIoU on the validation frames.
Config `model`: LMSCNetConfig keys (grid and num_classes come from the spec); `data`: root, train_sequences,
val_sequences, optional val_root (default: root), augment and crop ([cx, cy]: train on random crops of that
many voxels; evaluation uses whole scenes).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.utils.data import Dataset

from olsd_ros.config import ConfigError, checked
from olsd_ros.eval.metrics import SSCConfusion
from olsd_ros.lmscnet.config import LMSCNetConfig
from olsd_ros.lmscnet.dataset import ScanCompletionDataset, target_grid
from olsd_ros.lmscnet.model import predict_labels, ssc_loss
from olsd_ros.spec import SceneSpec, get_spec
from olsd_ros.taxonomy import IGNORE
from olsd_ros.train.config import TrainConfig, sequence_names

DATA_KEYS = ("root", "val_root", "train_sequences", "val_sequences", "augment", "crop")
Batch = tuple[torch.Tensor, torch.Tensor]


def class_weights(dataset: ScanCompletionDataset, num_classes: int) -> torch.Tensor:
    """float32 [C]: 1 / ln(count + e) of each class over the dataset's scored target voxels (LMSCNet's rule)."""
    counts = np.zeros(num_classes, dtype=np.float64)
    for frame in dataset.frames:
        target = target_grid(frame, dataset.spec)
        counts += np.bincount(target[target != IGNORE], minlength=num_classes)[:num_classes]
    return torch.tensor(1.0 / np.log(counts + np.e), dtype=torch.float32)


def network_config(model: dict[str, Any], spec: SceneSpec, stage: str) -> LMSCNetConfig:
    """The BEV network of a config's `model` (LMSCNetConfig keys but grid and num_classes, from `spec`)."""
    derived = {"grid": list(spec.grid), "num_classes": spec.num_classes}
    clash = sorted(k for k in derived if k in model)
    if clash:
        raise ConfigError(f"{stage} model: {clash} come from the {spec.name} spec; remove them")
    return LMSCNetConfig.from_dict({**derived, **model})


def pair_datasets(cfg: TrainConfig, spec: SceneSpec, config: LMSCNetConfig,
                  stage: str) -> tuple[ScanCompletionDataset, ScanCompletionDataset]:
    """(train, val) (scan occupancy, target) datasets of a config's `data` (DATA_KEYS; crop in multiples of the
    network's downsampling), shared by the baseline and the segmentation front end."""
    data = checked(dict(cfg.data), DATA_KEYS, f"{stage} data")
    if "root" not in data:
        raise ConfigError(f"{stage} data: missing 'root' (a folder holding sequences/NN/velodyne and voxels)")
    crop = data.get("crop")
    factor = 2 ** (len(config.channels) - 1)
    if crop is not None and (len(crop) != 2 or any(int(c) % factor for c in crop)):
        raise ConfigError(f"{stage} data: crop {crop} must be [cx, cy], multiples of {factor} voxels")
    root = data["root"]
    train = ScanCompletionDataset(root, sequence_names(data.get("train_sequences"), "train_sequences"), spec,
                                  bool(data.get("augment", True)), cfg.seed,
                                  None if crop is None else (int(crop[0]), int(crop[1])))
    val = ScanCompletionDataset(data.get("val_root", root), sequence_names(data.get("val_sequences"),
                                                                           "val_sequences"),
                                spec, augment=False, seed=cfg.seed)
    return train, val


def collate_pairs(items: list[Batch]) -> Batch:
    """-> occupancy bool [B, X, Y, Z], target uint8 [B, X, Y, Z]."""
    occupancy, target = zip(*items, strict=True)
    return torch.stack(occupancy), torch.stack(target)


class LMSCNetTask:
    """Trainer task of stage `lmscnet` (see olsd_ros.train.trainer.Task)."""

    def __init__(self, cfg: TrainConfig) -> None:
        self.cfg, self.spec = cfg, get_spec(cfg.spec)
        self.config = network_config(cfg.model, self.spec, "lmscnet")
        self.train_set, self.val_set = pair_datasets(cfg, self.spec, self.config, "lmscnet")
        self.weights = class_weights(self.train_set, self.spec.num_classes)

    def build_model(self) -> nn.Module:
        return self.config.build()

    def datasets(self) -> tuple[Dataset, Dataset]:
        return self.train_set, self.val_set

    def collate(self, items: list[Batch]) -> Batch:
        return collate_pairs(items)

    def loss(self, model: nn.Module, batch: Batch, device: torch.device) -> tuple[torch.Tensor, dict[str, float]]:
        occupancy, target = (t.to(device) for t in batch)
        loss = ssc_loss(model(occupancy), target, self.weights.to(device))
        return loss, {"ce": loss.item()}

    def evaluate(self, model: nn.Module, batches: Iterator[Batch], device: torch.device) -> dict[str, float]:
        """Weighted CE and the official completion IoU, precision, recall and mIoU over the batches."""
        confusion, ce, n = SSCConfusion(self.spec.num_classes), 0.0, 0
        for occupancy, target in batches:
            logits = model(occupancy.to(device))
            ce += float(ssc_loss(logits, target.to(device), self.weights.to(device)))
            confusion.add(predict_labels(logits).cpu().numpy(), target.numpy())
            n += 1
        scores = confusion.scores()
        keys = ("iou_completion", "miou", "precision", "recall")
        return {"ce": ce / max(n, 1), **{k: scores[k] for k in keys}}

    def model_config(self) -> dict[str, Any]:
        return {**self.config.to_dict(), "class_weights": [round(float(w), 5) for w in self.weights]}
