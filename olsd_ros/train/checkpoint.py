"""Checkpoints: safetensors weights + a YAML config with spec, sizes and provenance.

A stage directory holds `config.yaml` and `model.safetensors` (the weights used at inference,
EMA when trained with EMA); `config.yaml["weights"]["sha256"]` is verified on load. Weights are
never unpickled. Resumable training state lives in `train_state/` beside them.
"""

from __future__ import annotations

import hashlib
import subprocess
from pathlib import Path
from typing import Any

import torch
import yaml
from safetensors import SafetensorError
from safetensors.torch import load_file, save_file

from olsd_ros.data.atomic import atomic_path, write_text
from olsd_ros.errors import OlsdError

FORMAT_VERSION = 1
WEIGHTS = "model.safetensors"
CONFIG = "config.yaml"


class CheckpointError(OlsdError):
    """A model directory is missing, truncated, tampered with or made for another spec/stage."""


def sha256_of(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def git_revision(repo: Path | None = None) -> str:
    """The git commit of the source tree (with '-dirty' if modified), or 'unknown'."""
    cwd = repo or Path(__file__).resolve().parents[2]
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=cwd, capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=cwd,
                               capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if rev.returncode:
        return "unknown"
    return rev.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def save_tensors(path: Path, tensors: dict[str, torch.Tensor]) -> None:
    with atomic_path(path) as tmp:
        save_file({k: v.detach().contiguous().cpu() for k, v in tensors.items()}, str(tmp))


def save_model(stage_dir: str | Path, state: dict[str, torch.Tensor], config: dict[str, Any]) -> Path:
    """Write weights then config (with the weights' sha256 and the format version); returns the dir."""
    stage_dir = Path(stage_dir)
    save_tensors(stage_dir / WEIGHTS, state)
    meta = dict(config)
    meta["format_version"] = FORMAT_VERSION
    meta["weights"] = {"file": WEIGHTS, "sha256": sha256_of(stage_dir / WEIGHTS)}
    write_text(stage_dir / CONFIG, yaml.safe_dump(meta, sort_keys=False))
    return stage_dir


def read_config(stage_dir: str | Path) -> dict[str, Any]:
    path = Path(stage_dir) / CONFIG
    if not path.is_file():
        raise CheckpointError(f"{path}: missing; a model directory holds {CONFIG} and {WEIGHTS}")
    try:
        config = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise CheckpointError(f"{path}: not valid YAML ({exc})") from None
    if not isinstance(config, dict):
        raise CheckpointError(f"{path}: expected a mapping")
    return config


def load_model(stage_dir: str | Path, stage: str, spec_name: str | None = None) -> tuple[dict[str, Any], dict]:
    """(config, state dict) of a stage directory, after checking stage, spec, version and checksum."""
    stage_dir = Path(stage_dir)
    config = read_config(stage_dir)
    where = stage_dir / CONFIG
    if config.get("format_version") != FORMAT_VERSION:
        raise CheckpointError(f"{where}: format_version {config.get('format_version')}, expected {FORMAT_VERSION}")
    if config.get("stage") != stage:
        raise CheckpointError(f"{where}: holds a {config.get('stage')!r} model, expected {stage!r}")
    if spec_name is not None and config.get("spec") != spec_name:
        raise CheckpointError(f"{where}: made for the {config.get('spec')!r} spec, expected {spec_name!r}")
    weights = stage_dir / config.get("weights", {}).get("file", WEIGHTS)
    if not weights.is_file():
        raise CheckpointError(f"{weights}: missing weights file")
    expected = config.get("weights", {}).get("sha256")
    actual = sha256_of(weights)
    if expected != actual:
        raise CheckpointError(f"{weights}: sha256 {actual[:12]}... does not match {where} ({str(expected)[:12]}...); "
                              "the file is truncated or not the one this config describes")
    try:
        state = load_file(str(weights))
    except (SafetensorError, OSError) as exc:
        raise CheckpointError(f"{weights}: unreadable safetensors file ({exc})") from None
    return config, state
