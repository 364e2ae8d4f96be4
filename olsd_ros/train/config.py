"""Training configs: a YAML file with `stage`, `spec`, `seed`, `device`, `data`, `model`, `train`, `out`."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import yaml

from olsd_ros.config import ConfigError, dataclass_from


@dataclass
class OptimConfig:
    steps: int = 1000
    batch_size: int = 2
    lr: float = 1e-3
    weight_decay: float = 0.01
    betas: tuple[float, float] = (0.9, 0.99)
    warmup_steps: int = 50
    grad_clip: float = 1.0
    ema_decay: float = 0.999
    num_workers: int = 2
    eval_every: int = 250
    ckpt_every: int = 250
    log_every: int = 10
    eval_batches: int = 8
    max_wall_s: float | None = None  # stop early (evaluate, save, export) once the steps took this long: a
    #                                  baseline given the same wall clock as the run it is compared with


@dataclass
class TrainConfig:
    stage: str
    spec: str = "kitti"
    seed: int = 0
    device: str = "auto"
    threads: int = 0  # torch intra-op threads; 0 = torch's default (set 1 when jobs share few cores)
    data: dict[str, Any] = field(default_factory=dict)
    model: dict[str, Any] = field(default_factory=dict)
    train: OptimConfig = field(default_factory=OptimConfig)
    out: str = "runs/default"

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["train"]["betas"] = list(self.train.betas)
        return d


def load_config(path: str | Path, overrides: dict[str, Any] | None = None,
                train_overrides: dict[str, Any] | None = None) -> TrainConfig:
    """Parse a YAML training config; `overrides` replace top-level keys (e.g. out, device), `train_overrides`
    keys of its `train` section (e.g. max_wall_s); None values leave the config's."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such config file")
    try:
        raw = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})") from None
    raw.update({k: v for k, v in (overrides or {}).items() if v is not None})
    if "stage" not in raw:
        raise ConfigError(f"{path}: missing 'stage' (vae, structure or latent)")
    train = raw.pop("train", {}) or {}
    train.update({k: v for k, v in (train_overrides or {}).items() if v is not None})
    if train.get("max_wall_s") is not None and not train["max_wall_s"] > 0:
        raise ConfigError(f"{path}: train.max_wall_s must be a number of seconds > 0, got {train['max_wall_s']}")
    try:
        cfg = dataclass_from(TrainConfig, raw, str(path))
        cfg.train = dataclass_from(OptimConfig, train, f"{path}: train")
    except TypeError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    return cfg


def sequence_names(values: Any, key: str) -> list[str]:
    """YAML sequence ids as folder names (a bare 0 or 00 in YAML is the int 0 -> '00')."""
    if not isinstance(values, list) or not values:
        raise ConfigError(f"data: {key} must be a non-empty list of sequence names")
    return [f"{v:02d}" if isinstance(v, int) else str(v) for v in values]


