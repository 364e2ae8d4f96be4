"""The refinement head's training task for the shared Trainer (`olsd train refine --config ...`).

Data: the refinement cache (cache.py) of the pipeline in `data.model`, built (or resumed) first from the scans
of `root` / `val_root`. Loss: cross-entropy at the head's candidate voxels (near the completion's surfaces, not
carved) whose target is scored, with LMSCNet's class weights 1 / ln(count + e) over those voxels of the
training frames, plus `keep_weight` x the cross-entropy toward the completion's own class at the candidates whose
target is not scored (refine_loss; empty where the front end's completion filled it: dataset.py). Evaluation:
the official completion IoU / mIoU of the refined grids with the observation applied (hits occupied, carved
voxels empty) on whole validation scenes, and the same of the input completions (`input_*`) for comparison.
`unscored_added`: the share of the refined grids' occupied voxels that the head added where the target is not scored.
Config `data`: model, root, train_sequences, val_sequences, cache, val_cache, optional val_root (default: root),
augment, crop ([cx, cy], multiples of the U-Net's downsampling), keep_weight (default 0); `model`: RefineConfig
keys (grid and num_classes come from the spec).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn
from torch.utils.data import Dataset

from olsd_ros.config import ConfigError, checked, resolve_device
from olsd_ros.eval.metrics import SSCConfusion
from olsd_ros.refine.cache import build_refine_cache
from olsd_ros.refine.config import RefineConfig
from olsd_ros.refine.dataset import Item, RefinePairs
from olsd_ros.refine.evaluate import SCORES
from olsd_ros.refine.model import RefineHead, candidates, observed
from olsd_ros.refine.pretrained import upstream_checksums
from olsd_ros.spec import get_spec
from olsd_ros.taxonomy import IGNORE
from olsd_ros.train.config import TrainConfig, sequence_names

DATA_KEYS = ("model", "root", "val_root", "train_sequences", "val_sequences", "cache", "val_cache", "augment", "crop",
             "keep_weight")
Batch = tuple[torch.Tensor, ...]


def refine_loss(model: RefineHead, completion: torch.Tensor, visibility: torch.Tensor, target: torch.Tensor,
                weights: torch.Tensor | None = None, keep_weight: float = 0.0,
                evidence: torch.Tensor | None = None, keep: torch.Tensor | None = None) -> torch.Tensor:
    """Weighted CE of the head's logits against target at its candidate voxels whose target is scored (uint8
    [B, X, Y, Z] each; evidence [B, X, Y, Z, 2] for a head that reads it), plus `keep_weight` x the mean CE
    against the completion's own class at the candidates whose target is not scored (the space no scan of the
    sequence saw: without it nothing holds the head there and it invents geometry, e.g. whole layers of `trunk`
    above the scored heights). keep uint8 [B, X, Y, Z]: the class that term pulls toward (default: the
    completion; dataset.py empties the voxels a front end's fill added)."""
    keep = completion if keep is None else keep
    near = model.candidates(completion, visibility)
    scored = near & (target != IGNORE)
    kept = near & (target == IGNORE) & (completion != IGNORE) if keep_weight > 0 else torch.zeros_like(scored)
    voxels = scored | kept
    logits = model.voxel_logits(completion, visibility, voxels, evidence)
    is_scored = scored[voxels]
    if bool(is_scored.any()):
        loss = F.cross_entropy(logits[is_scored], target[voxels][is_scored].long(), weight=weights)
    else:  # a crop without scored candidates (e.g. an empty corner of a yard): the weighted mean would be 0 / 0
        loss = logits.sum() * 0.0
    if bool(kept.any()):
        loss = loss + keep_weight * F.cross_entropy(logits[~is_scored], keep[voxels][~is_scored].long())
    return loss


class RefineTask:
    """Trainer task of stage `refine` (see olsd_ros.train.trainer.Task)."""

    def __init__(self, cfg: TrainConfig) -> None:
        self.cfg, self.spec = cfg, get_spec(cfg.spec)
        data = checked(dict(cfg.data), DATA_KEYS, "refine data")
        missing = [k for k in ("model", "root", "cache", "val_cache") if k not in data]
        if missing:
            raise ConfigError(f"refine data: missing {missing} (the pipeline model dir, the scans and the caches)")
        self.config = RefineConfig.from_dict({"grid": list(self.spec.grid), "num_classes": self.spec.num_classes,
                                              **dict(cfg.model)})
        crop = data.get("crop")
        factor = 2 ** (len(self.config.channels) - 1)
        if crop is not None and (len(crop) != 2 or any(int(c) % factor for c in crop)):
            raise ConfigError(f"refine data: crop {crop} must be [cx, cy], multiples of {factor} voxels")
        train_seqs = sequence_names(data.get("train_sequences"), "train_sequences")
        val_seqs = sequence_names(data.get("val_sequences"), "val_sequences")
        device, evidence = resolve_device(cfg.device), self.config.evidence > 0
        build_refine_cache(data["model"], data["root"], train_seqs, data["cache"], device, cfg.seed,
                           evidence=evidence)
        build_refine_cache(data["model"], data.get("val_root", data["root"]), val_seqs, data["val_cache"], device,
                           cfg.seed, evidence=evidence)
        self.upstream = upstream_checksums(data["model"])
        self.train_set = RefinePairs(data["cache"], train_seqs, self.upstream, bool(data.get("augment", True)),
                                     cfg.seed, None if crop is None else (int(crop[0]), int(crop[1])), evidence)
        self.val_set = RefinePairs(data["val_cache"], val_seqs, self.upstream, augment=False, seed=cfg.seed,
                                   evidence=evidence)
        self.weights = self._class_weights()
        self.keep_weight = float(data.get("keep_weight", 0.0))
        if self.keep_weight < 0:
            raise ConfigError(f"refine data: keep_weight must be >= 0, got {self.keep_weight}")

    def _class_weights(self) -> torch.Tensor:
        counts = np.zeros(self.spec.num_classes, dtype=np.float64)
        for i in range(len(self.train_set)):
            completion, visibility, target = (torch.from_numpy(a)[None] for a in self.train_set.load(i)[:3])
            scored = candidates(completion, visibility, self.config.reach) & (target != IGNORE)
            t = target[scored].long()
            counts += np.bincount(t.numpy(), minlength=self.spec.num_classes)[: self.spec.num_classes]
        return torch.tensor(1.0 / np.log(counts + math.e), dtype=torch.float32)

    def build_model(self) -> nn.Module:
        return self.config.build()

    def datasets(self) -> tuple[Dataset, Dataset]:
        return self.train_set, self.val_set

    def collate(self, items: list[Item]) -> Batch:
        """-> completion, visibility, target, keep uint8 [B, X, Y, Z] (and evidence [B, X, Y, Z, 2])."""
        return tuple(torch.stack(t) for t in zip(*items, strict=True))  # type: ignore[return-value]

    def loss(self, model: nn.Module, batch: Batch, device: torch.device) -> tuple[torch.Tensor, dict[str, float]]:
        completion, visibility, target, keep, *evidence = (t.to(device) for t in batch)
        loss = refine_loss(model, completion, visibility, target, self.weights.to(device), self.keep_weight,
                           evidence[0] if evidence else None, keep)
        return loss, {"ce": loss.item()}

    def evaluate(self, model: nn.Module, batches: Iterator[Batch], device: torch.device) -> dict[str, float]:
        """The official scores of the refined and of the input grids (observation applied) over the batches."""
        refined, given = SSCConfusion(self.spec.num_classes), SSCConfusion(self.spec.num_classes)
        added = occupied = 0
        for completion, visibility, target, _, *evidence in batches:
            c, v = completion.to(device), visibility.to(device)
            e = evidence[0].to(device) if evidence else None
            grid = observed(model.refine(c, v, e), c, v).cpu()
            refined.add(grid.numpy(), target.numpy())
            given.add(completion.numpy(), target.numpy())
            added += int(((grid > 0) & (completion == 0) & (target == IGNORE)).sum())
            occupied += int((grid > 0).sum())
        a, b = refined.scores(), given.scores()
        return {**{k: a[k] for k in SCORES}, **{f"input_{k}": b[k] for k in SCORES[:2]},
                "unscored_added": added / max(occupied, 1)}

    def model_config(self) -> dict[str, Any]:
        return {**self.config.to_dict(), "upstream": self.upstream,
                "class_weights": [round(float(w), 5) for w in self.weights]}
