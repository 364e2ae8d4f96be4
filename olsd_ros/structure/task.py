"""The structure-diffusion training task for the shared Trainer (`olsd train structure --config ...`).

Data: ground-truth semantic grids -> split grid (coarse cell occupied iff any voxel holds a label other than
empty 0 / ignore 255) in {-1, +1}; a conditional model (`model.condition`) trains on (scan features, split grid)
pairs of the ground-truth frames, the condition zeroed for a `cond_dropout` share of the samples. Loss: MSE to
the `prediction_type` target at a uniform random timestep. Config `model`: StructureConfig keys, plus
`eval: {timesteps, samples, steps}`; `data`: root, train_sequences, val_sequences, optional val_root, augment,
carving_margin (the ray-carving rule of the scan features, grid.carving.MARGINS; default "voxel").
"""

from __future__ import annotations

from collections.abc import Iterator
from functools import partial
from typing import Any

import torch
import torch.nn.functional as F
from torch import nn
from torch.utils.data import Dataset

from olsd_ros.config import ConfigError, checked
from olsd_ros.data.ssc_dataset import SemanticGridDataset
from olsd_ros.diffusion import randn
from olsd_ros.grid.carving import MARGINS
from olsd_ros.spec import get_spec
from olsd_ros.structure.config import StructureConfig
from olsd_ros.structure.dataset import ScanStructureDataset, split_signal
from olsd_ros.structure.model import as_model_fn
from olsd_ros.train.config import TrainConfig, sequence_names

EVAL_DEFAULTS: dict[str, Any] = {"timesteps": [50, 250, 500, 750], "samples": 4, "steps": 10}
DATA_KEYS = ("root", "val_root", "train_sequences", "val_sequences", "augment", "carving_margin")
Batch = tuple[torch.Tensor, "torch.Tensor | None"]


class StructureTask:
    """Trainer task of stage `structure` (see olsd_ros.train.trainer.Task)."""

    def __init__(self, cfg: TrainConfig) -> None:
        self.cfg, self.spec = cfg, get_spec(cfg.spec)
        model = dict(cfg.model)
        self.eval_cfg = {**EVAL_DEFAULTS, **checked(model.pop("eval", {}) or {}, EVAL_DEFAULTS, "structure eval")}
        self.config = StructureConfig.from_dict({"coarse": list(self.spec.coarse), **model})
        if self.config.coarse != self.spec.coarse:
            raise ConfigError(f"structure model: coarse {self.config.coarse} differs from the {self.spec.name} "
                              f"spec's {self.spec.coarse}")
        self.data = checked(dict(cfg.data), DATA_KEYS, "structure data")
        if "root" not in self.data:
            raise ConfigError("structure data: missing 'root' (a folder holding sequences/NN/voxels/*.label)")
        self.margin = str(self.data.get("carving_margin", "voxel"))  # of the scan features; see models_dir
        if self.margin not in MARGINS:
            raise ConfigError(f"structure data: carving_margin {self.margin!r} is not one of {', '.join(MARGINS)}")
        self.schedule, self.sampler = self.config.build_schedule(), self.config.build_sampler()

    def build_model(self) -> nn.Module:
        return self.config.build_unet()

    def datasets(self) -> tuple[Dataset, Dataset]:
        root, seed = self.data["root"], self.cfg.seed
        kind = partial(ScanStructureDataset, margin=self.margin) if self.config.conditional else SemanticGridDataset
        train = kind(root, sequence_names(self.data.get("train_sequences"), "train_sequences"), self.spec,
                     augment=bool(self.data.get("augment", True)), seed=seed)
        val = kind(self.data.get("val_root", root), sequence_names(self.data.get("val_sequences"), "val_sequences"),
                   self.spec, augment=False, seed=seed)
        return train, val

    def collate(self, items: list[Any]) -> Batch:
        """-> (split grids float32 [B, 1, cx, cy, cz] in {-1, +1}, scan features [B, K, cx, cy, cz] or None)."""
        if not self.config.conditional:
            return torch.where(split_signal(torch.stack(items), self.spec), 1.0, -1.0)[:, None], None
        features, split = zip(*items, strict=True)
        return torch.where(torch.stack(split), 1.0, -1.0)[:, None], torch.stack(features)

    def loss(self, model: nn.Module, batch: Batch, device: torch.device) -> tuple[torch.Tensor, dict[str, float]]:
        x0, cond = batch[0].to(device), batch[1]
        t = torch.randint(0, self.schedule.num_train_timesteps, (x0.shape[0],), device=device)
        noise = torch.randn_like(x0)
        if cond is not None:
            keep = torch.rand(x0.shape[0], device=device) >= self.config.cond_dropout
            cond = cond.to(device) * keep[:, None, None, None, None]
        out = model(self.schedule.q_sample(x0, t, noise), t, cond)
        loss = F.mse_loss(out, self.schedule.target(x0, noise, t, self.config.prediction_type))
        return loss, {"mse": loss.item()}

    def evaluate(self, model: nn.Module, batches: Iterator[Batch], device: torch.device) -> dict[str, float]:
        """Denoising MSE at fixed timesteps (seeded noise); the occupancy rate of a few unconditional DDIM samples
        against the validation data's; for a conditional model, the coarse-cell IoU of completions from the
        validation scans at 1 and `steps` DDIM steps and the denoising MSE with the condition dropped."""
        g = torch.Generator(device=device).manual_seed(self.cfg.seed)
        timesteps, pt, c = [int(t) for t in self.eval_cfg["timesteps"]], self.config.prediction_type, self.config
        mse, occupancy, n = dict.fromkeys(timesteps, 0.0), 0.0, 0
        mse_uncond = dict.fromkeys(timesteps, 0.0)  # a conditional model's dropped-condition mode (generation)
        hits = {1: [0, 0], int(self.eval_cfg["steps"]): [0, 0]}
        for x0, cond in batches:
            x0 = x0.to(device)
            cond = None if cond is None else cond.to(device)
            for t in timesteps:
                noise = randn(x0.shape, g, device)
                tt = torch.full((x0.shape[0],), t, device=device)
                xt, target = self.schedule.q_sample(x0, tt, noise), self.schedule.target(x0, noise, tt, pt)
                mse[t] += float(F.mse_loss(model(xt, tt, cond), target))
                if cond is not None:
                    mse_uncond[t] += float(F.mse_loss(model(xt, tt, None), target))
            occupancy += float((x0 > 0).float().mean())
            n += 1
            for steps, h in hits.items() if cond is not None else ():
                pred = self.sampler.sample(as_model_fn(model, cond), x0.shape, steps, g, device) > 0
                h[0] += int((pred & (x0 > 0)).sum())
                h[1] += int((pred | (x0 > 0)).sum())
        samples = self.sampler.sample(as_model_fn(model), (int(self.eval_cfg["samples"]), 1, *c.coarse),
                                      int(self.eval_cfg["steps"]), g, device)
        occ_sample, occ_val = float((samples > 0).float().mean()), occupancy / max(n, 1)
        out = {**{f"mse_t{t}": v / max(n, 1) for t, v in mse.items()}, "occupancy_val": occ_val,
               "occupancy_sample": occ_sample, "occupancy_gap": abs(occ_sample - occ_val)}
        if c.conditional:
            out.update({f"coarse_iou_{s}step": h[0] / max(h[1], 1) for s, h in hits.items()})
            out.update({f"mse_uncond_t{t}": v / max(n, 1) for t, v in mse_uncond.items()})
        return out

    def model_config(self) -> dict[str, Any]:
        return self.config.to_dict()
