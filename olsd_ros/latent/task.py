"""The latent-diffusion training task for the shared Trainer (`olsd train latent --config ...`).

Data: the latent cache (`olsd_ros.latent.cache`); with `data.vae` (+ `root`) the cache is built (or resumed)
first. Batches are B cached frames on one batched depth-5 graph, latents scaled to (z - mean) / std with the
train cache's stats. Loss: MSE to the `prediction_type` target at a uniform random timestep per scene.
Config `data`: cache, train_sequences, val_sequences, and optionally val_cache (default: cache), vae, root,
val_root (default: root), carving_margin (the ray-carving rule of the scan condition, grid.carving.MARGINS;
default "voxel"). A scan-conditioned model (`model.cond_channels` > 0, set from the spec when `data.segment`
is given) also needs `segment` (the segmentation front end labeling the scans' hits), `condition` and
`val_condition` (the scan-condition caches, built from root / val_root if missing); its condition is dropped
(zeros) for a share `model.cond_dropout` of the scenes. Config `model`: LatentConfig keys (latent_dim comes from
the cache), plus `eval: {timesteps, samples, steps}`.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import torch
import torch.nn.functional as F
from torch import nn
from torch.utils.data import Dataset

from olsd_ros.config import ConfigError, checked, resolve_device
from olsd_ros.diffusion import randn
from olsd_ros.grid.carving import MARGINS
from olsd_ros.latent.cache import build_latent_cache, read_index, vae_checksum
from olsd_ros.latent.condition import num_channels
from olsd_ros.latent.config import LatentConfig, LatentScale
from olsd_ros.latent.dataset import LatentBatch, LatentCacheDataset, build_condition_cache, collate_latents
from olsd_ros.latent.graphs import LATENT_DEPTH
from olsd_ros.latent.model import as_model_fn
from olsd_ros.spec import get_spec
from olsd_ros.train.config import TrainConfig, sequence_names

EVAL_DEFAULTS: dict[str, Any] = {"timesteps": [50, 250, 500, 750], "samples": 1, "steps": 10}
DATA_KEYS = ("cache", "val_cache", "vae", "root", "val_root", "train_sequences", "val_sequences", "segment",
             "condition", "val_condition", "carving_margin")


class LatentTask:
    """Trainer task of stage `latent` (see olsd_ros.train.trainer.Task)."""

    def __init__(self, cfg: TrainConfig) -> None:
        self.cfg = cfg
        data = checked(dict(cfg.data), DATA_KEYS, "latent data")
        if "cache" not in data:
            raise ConfigError("latent data: missing 'cache' (the latent cache directory)")
        self.margin = str(data.get("carving_margin", "voxel"))  # of the scan condition
        if self.margin not in MARGINS:
            raise ConfigError(f"latent data: carving_margin {self.margin!r} is not one of {', '.join(MARGINS)}")
        self.train_sequences = sequence_names(data.get("train_sequences"), "train_sequences")
        self.val_sequences = sequence_names(data.get("val_sequences"), "val_sequences")
        self.cache, self.val_cache = str(data["cache"]), str(data.get("val_cache", data["cache"]))
        self.vae_sha256 = self._build_caches(data) if "vae" in data else read_index(self.cache)["vae_sha256"]
        index = read_index(self.cache, self.vae_sha256)
        model = dict(cfg.model)
        self.eval_cfg = {**EVAL_DEFAULTS, **checked(model.pop("eval", {}) or {}, EVAL_DEFAULTS, "latent eval")}
        if model.setdefault("latent_dim", index["latent_dim"]) != index["latent_dim"]:
            raise ConfigError(f"latent model: latent_dim {model['latent_dim']} differs from the cache's "
                              f"{index['latent_dim']}")
        self.conditions = self._build_conditions(data, model)
        self.config = LatentConfig.from_dict(model)
        self.scale = LatentScale.from_dict(index["stats"])
        self.schedule = self.config.build_schedule()

    def _build_conditions(self, data: dict[str, Any], model: dict[str, Any]) -> tuple[str, str] | None:
        """The (train, val) scan-condition caches of a conditional model (built if needed), else None."""
        if "segment" not in data:
            if model.get("cond_channels", 0):
                raise ConfigError("latent data: a conditional model (cond_channels > 0) needs 'segment', "
                                  "'condition' and 'val_condition'")
            return None
        missing = [k for k in ("root", "condition", "val_condition") if k not in data]
        if missing:
            raise ConfigError(f"latent data: 'segment' needs {missing} too (scans and the condition caches)")
        spec = get_spec(self.cfg.spec)
        if model.setdefault("cond_channels", num_channels(spec.num_classes)) != num_channels(spec.num_classes):
            raise ConfigError(f"latent model: cond_channels {model['cond_channels']} differs from the "
                              f"{num_channels(spec.num_classes)} scan-condition channels of {spec.name}")
        device = resolve_device(self.cfg.device)
        build_condition_cache(data["root"], self.train_sequences, data["condition"], spec, data["segment"], device,
                              margin=self.margin)
        build_condition_cache(data.get("val_root", data["root"]), self.val_sequences, data["val_condition"], spec,
                              data["segment"], device, margin=self.margin)
        return str(data["condition"]), str(data["val_condition"])

    def _build_caches(self, data: dict[str, Any]) -> str:
        """Encode the train (and val) frames with data.vae into the caches; returns the VAE checksum."""
        if "root" not in data:
            raise ConfigError("latent data: 'vae' needs 'root' (sequences/NN/voxels/*.label) to build the cache")
        device = resolve_device(self.cfg.device)
        val_root = data.get("val_root", data["root"])
        if self.val_cache == self.cache and val_root == data["root"]:
            build_latent_cache(data["vae"], data["root"], self.train_sequences + self.val_sequences, self.cache, device)
        else:
            build_latent_cache(data["vae"], data["root"], self.train_sequences, self.cache, device)
            build_latent_cache(data["vae"], val_root, self.val_sequences, self.val_cache, device)
        return vae_checksum(data["vae"])

    def build_model(self) -> nn.Module:
        return self.config.build_unet()

    def datasets(self) -> tuple[Dataset, Dataset]:
        train_cond, val_cond = self.conditions or (None, None)
        return (LatentCacheDataset(self.cache, self.train_sequences, self.vae_sha256, train_cond),
                LatentCacheDataset(self.val_cache, self.val_sequences, self.vae_sha256, val_cond))

    def collate(self, items: list[dict[str, torch.Tensor]]) -> LatentBatch:
        """Cached items -> one LatentBatch with scaled latents."""
        return collate_latents(items, torch.tensor(self.scale.mean), self.scale.std, self.config.full_depth,
                               self.config.cross_depth)

    def _noised(self, x0: torch.Tensor, batch: torch.Tensor, t: torch.Tensor,
                noise: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(x_t, target) [N5, C] for per-scene timesteps t [B] (node timesteps t[batch])."""
        tn = t[batch]
        return self.schedule.q_sample(x0, tn, noise), self.schedule.target(x0, noise, tn, self.config.prediction_type)

    def loss(self, model: nn.Module, batch: LatentBatch,
             device: torch.device) -> tuple[torch.Tensor, dict[str, float]]:
        batch = batch.to(device)
        g = batch.graphs.graphs[LATENT_DEPTH]
        t = torch.randint(0, self.schedule.num_train_timesteps, (batch.graphs.octree.batch_size,), device=device)
        x_t, target = self._noised(batch.x0, g.batch, t, torch.randn_like(batch.x0))
        cond = batch.cond
        if cond is not None:
            keep = torch.rand(len(t), device=device) >= self.config.cond_dropout
            cond = cond * keep[g.batch, None].to(cond.dtype)
        loss = F.mse_loss(model(x_t, t, batch.graphs, cond), target)
        return loss, {"mse": loss.item()}

    def evaluate(self, model: nn.Module, batches: Iterator[LatentBatch], device: torch.device) -> dict[str, float]:
        """Denoising MSE at fixed timesteps (seeded noise) on held-out frames, and the std (scaled units; the
        data's is ~1) of DDIM samples on the structures of the first `eval.samples` batches."""
        g = torch.Generator(device=device).manual_seed(self.cfg.seed)
        timesteps = [int(t) for t in self.eval_cfg["timesteps"]]
        mse, data_std, sample_std, n, m = dict.fromkeys(timesteps, 0.0), 0.0, 0.0, 0, 0
        for batch in batches:
            batch = batch.to(device)
            b, rows = batch.graphs.octree.batch_size, batch.graphs.graphs[LATENT_DEPTH].batch
            for t in timesteps:
                tt = torch.full((b,), t, device=device)
                x_t, target = self._noised(batch.x0, rows, tt, randn(batch.x0.shape, g, device))
                mse[t] += float(F.mse_loss(model(x_t, tt, batch.graphs, batch.cond), target))
            data_std, n = data_std + float(batch.x0.std()), n + 1
            if m < int(self.eval_cfg["samples"]):
                c = self.config
                x = c.build_sampler().sample(as_model_fn(model, batch.graphs, batch.cond), tuple(batch.x0.shape),
                                             int(self.eval_cfg["steps"]), g, device)
                sample_std, m = sample_std + float(x.std()), m + 1
        out = {**{f"mse_t{t}": v / max(n, 1) for t, v in mse.items()}, "data_std": data_std / max(n, 1)}
        if m:
            out["sample_std"] = sample_std / m
        return out

    def model_config(self) -> dict[str, Any]:
        return {**self.config.to_dict(), "scale": self.scale.to_dict(), "vae_sha256": self.vae_sha256,
                "eval": dict(self.eval_cfg)}
