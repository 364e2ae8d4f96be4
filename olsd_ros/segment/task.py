"""The segmenter's training task for the shared Trainer (`olsd train segment --config ...`).

Data: as the LMSCNet baseline's (olsd_ros.lmscnet.dataset): the occupancy of each ground-truth frame's scan against
its voxel labels. Loss: cross-entropy over classes 1..C-1 at the hit voxels whose target is a class 1..C-1 only
(unhit voxels, empty and IGNORE targets skipped), with LMSCNet's class weights 1 / ln(count + e), counted over those
voxels of the training frames (no empty class, so the weights stay within a few x of each other).
Evaluation: the CE, hit_accuracy and hit_miou over the scored hit voxels of the validation frames.
Config `model`: LMSCNetConfig keys (grid and num_classes come from the spec); `data`: root, train_sequences,
val_sequences, optional val_root (default: root), augment and crop ([cx, cy] random training crops, in voxels).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.utils.data import Dataset

from olsd_ros.lmscnet.dataset import ScanCompletionDataset
from olsd_ros.lmscnet.task import collate_pairs, network_config, pair_datasets
from olsd_ros.segment.model import Segmenter, hit_labels, hit_loss, scored_hits
from olsd_ros.spec import get_spec
from olsd_ros.train.config import TrainConfig

Batch = tuple[torch.Tensor, torch.Tensor]


def hit_class_weights(dataset: ScanCompletionDataset, num_classes: int) -> torch.Tensor:
    """float32 [C]: 1 / ln(count + e) of each class over the dataset's scored hit voxels (entry 0 unused)."""
    counts = torch.zeros(num_classes, dtype=torch.float64)
    for i in range(len(dataset)):
        occupancy, target = (torch.from_numpy(a) for a in dataset.load(i))
        counts += torch.bincount(target[scored_hits(occupancy, target)].long(), minlength=num_classes)
    return (1.0 / torch.log(counts + math.e)).float()


def hit_scores(confusion: torch.Tensor) -> dict[str, float]:
    """hit_accuracy and hit_miou (over the classes present in the targets) of a confusion int64 [C, C] of scored
    hit voxels (rows: target, columns: prediction); 0 for both without any."""
    tp = confusion.diag().double()
    present = confusion.sum(1) > 0
    union = (confusion.sum(0) + confusion.sum(1)).double() - tp
    miou = (tp[present] / union[present]).mean() if present.any() else torch.zeros(())
    return {"hit_accuracy": float(tp.sum() / confusion.sum().clamp_min(1)), "hit_miou": float(miou)}


def hit_class_iou(confusion: torch.Tensor, names: tuple[str, ...]) -> dict[str, float]:
    """IoU of each class 1..C-1 present in the targets of a confusion int64 [C, C] (as hit_scores'), by name."""
    tp = confusion.diag().double()
    union = (confusion.sum(0) + confusion.sum(1)).double() - tp
    return {names[c]: float(tp[c] / union[c]) for c in range(1, len(names)) if confusion[c].sum() > 0}


def hit_confusion(segmenter: Segmenter, pairs: Iterable[tuple[np.ndarray, np.ndarray]], num_classes: int,
                  ) -> torch.Tensor:
    """int64 [C, C] confusion (rows: target) of a segmenter's labels at the scored hit voxels of (occupancy bool,
    target uint8 [X, Y, Z]) pairs."""
    confusion = torch.zeros(num_classes, num_classes, dtype=torch.long)
    for occupancy, target in pairs:
        occ, tgt = torch.from_numpy(occupancy), torch.from_numpy(target)
        confusion += hit_pairs(tgt, torch.from_numpy(segmenter.label_hits(occupancy)), scored_hits(occ, tgt),
                               num_classes)
    return confusion


def hit_pairs(target: torch.Tensor, predicted: torch.Tensor, scored: torch.Tensor, num_classes: int) -> torch.Tensor:
    """int64 [C, C] counts of (target, predicted) ids over the True voxels of `scored` (all [B, X, Y, Z] or
    [X, Y, Z])."""
    pairs = target[scored].long() * num_classes + predicted[scored].long()
    return torch.bincount(pairs, minlength=num_classes * num_classes).view(num_classes, num_classes).cpu()


class SegmentTask:
    """Trainer task of stage `segment` (see olsd_ros.train.trainer.Task)."""

    def __init__(self, cfg: TrainConfig) -> None:
        self.cfg, self.spec = cfg, get_spec(cfg.spec)
        self.config = network_config(cfg.model, self.spec, "segment")
        self.train_set, self.val_set = pair_datasets(cfg, self.spec, self.config, "segment")
        self.weights = hit_class_weights(self.train_set, self.spec.num_classes)

    def build_model(self) -> nn.Module:
        return self.config.build()

    def datasets(self) -> tuple[Dataset, Dataset]:
        return self.train_set, self.val_set

    def collate(self, items: list[Batch]) -> Batch:
        return collate_pairs(items)

    def loss(self, model: nn.Module, batch: Batch, device: torch.device) -> tuple[torch.Tensor, dict[str, float]]:
        occupancy, target = (t.to(device) for t in batch)
        loss = hit_loss(model(occupancy), occupancy, target, self.weights.to(device))
        return loss, {"ce": loss.item()}

    def evaluate(self, model: nn.Module, batches: Iterator[Batch], device: torch.device) -> dict[str, float]:
        """Weighted CE, hit_accuracy (share of scored hit voxels labeled right) and hit_miou (mean IoU over the
        classes 1..C-1 present in the targets, over the scored hit voxels) of the batches."""
        c, weights = self.spec.num_classes, self.weights.to(device)
        confusion, ce, n = torch.zeros(c, c, dtype=torch.long), 0.0, 0
        for batch in batches:
            occupancy, target = (t.to(device) for t in batch)
            logits = model(occupancy)
            ce += float(hit_loss(logits, occupancy, target, weights))
            confusion += hit_pairs(target, hit_labels(logits, occupancy), scored_hits(occupancy, target), c)
            n += 1
        return {"ce": ce / max(n, 1), **hit_scores(confusion)}

    def model_config(self) -> dict[str, Any]:
        return {**self.config.to_dict(), "class_weights": [round(float(w), 5) for w in self.weights]}
