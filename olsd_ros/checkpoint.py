"""Checkpoints: safetensors weights + a YAML config with spec, sizes and provenance.

A stage directory holds `config.yaml` and `model.safetensors` (the weights used at inference,
EMA when trained with EMA); `config.yaml["weights"]["sha256"]` is verified on load. Weights are
never unpickled. Resumable training state lives in `train_state/` beside them.
"""

from __future__ import annotations

import hashlib
import subprocess
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import torch
import yaml
from safetensors import SafetensorError
from safetensors.torch import load, save_file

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
    cwd = repo or Path(__file__).resolve().parents[1]  # the clone holding olsd_ros/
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


PICKLE_MAGIC = (b"\x80", b"PK\x03\x04")
"""How pickles (protocol 2+) and torch.save zip archives begin: such files are refused, never unpickled."""


def read_config(stage_dir: str | Path) -> dict[str, Any]:
    """The mapping in `stage_dir/config.yaml`; CheckpointError naming the file when missing or malformed."""
    path = Path(stage_dir) / CONFIG
    if not path.is_file():
        raise CheckpointError(f"{path}: missing; a model directory holds {CONFIG} and {WEIGHTS} "
                              "(train it with `olsd train <stage>` or point at a trained model)")
    try:
        config = yaml.safe_load(path.read_text())
    except (yaml.YAMLError, UnicodeDecodeError, OSError) as exc:
        detail = " ".join(str(exc).split())
        raise CheckpointError(f"{path}: not valid YAML ({detail}); restore the file saved with the model") from None
    if not isinstance(config, dict):
        raise CheckpointError(f"{path}: expected a mapping (stage, spec, model, weights, ...), got "
                              f"{type(config).__name__}; restore the file saved with the model")
    return config


def _check_format(where: Path, config: dict[str, Any]) -> None:
    """format_version must be a positive int <= FORMAT_VERSION (missing: 1, configs saved before the field)."""
    version = config.get("format_version", 1)
    if type(version) is not int or version < 1:
        raise CheckpointError(f"{where}: format_version {version!r} is not a positive integer; "
                              "restore the file saved with the model")
    if version > FORMAT_VERSION:
        raise CheckpointError(f"{where}: format_version {version} is newer than this olsd_ros reads "
                              f"({FORMAT_VERSION}); update olsd_ros or use a model saved by this version")


def _weights_entry(where: Path, config: dict[str, Any]) -> tuple[str, str]:
    """(file name, sha256) of config["weights"]; the file must sit in the stage directory."""
    entry = config.get("weights")
    if not isinstance(entry, dict) or not isinstance(entry.get("sha256"), str):
        raise CheckpointError(f"{where}: no weights.sha256 entry, so {WEIGHTS} cannot be verified; "
                              "restore the file saved with the model")
    name = entry.get("file", WEIGHTS)
    if not isinstance(name, str) or Path(name).name != name or name in ("", ".", ".."):
        raise CheckpointError(f"{where}: weights.file {name!r} must be a file name inside the model directory")
    return name, entry["sha256"]


def _read_weights(path: Path, expected_sha256: str, where: Path) -> dict[str, torch.Tensor]:
    """Tensors of a safetensors file whose bytes hash to `expected_sha256` (hashed and parsed from one read)."""
    if not path.is_file():
        raise CheckpointError(f"{path}: missing weights file; copy it back beside {where.name} or retrain the stage")
    data = path.read_bytes()
    actual = hashlib.sha256(data).hexdigest()
    if actual != expected_sha256:
        raise CheckpointError(f"{path}: sha256 {actual[:12]}... does not match {where} ({expected_sha256[:12]}...); "
                              "the file is truncated, corrupt or not the one this config describes: restore both "
                              "files of the model together")
    try:  # parsed first: a safetensors header length can start with the pickle byte 0x80 too
        return load(data)
    except (SafetensorError, ValueError, OSError) as exc:
        if data.startswith(PICKLE_MAGIC):
            raise CheckpointError(f"{path}: a pickle / torch.save file, not safetensors; weights are never "
                                  "unpickled (that can run code): convert it with safetensors.torch.save_file"
                                  ) from None
        raise CheckpointError(f"{path}: unreadable safetensors file ({exc}); restore or re-save the model") from None


def load_model(stage_dir: str | Path, stage: str | tuple[str, ...],
               spec_name: str | None = None) -> tuple[dict[str, Any], dict]:
    """(config, state dict) of a stage directory, after checking version, stage (one of `stage`), spec and
    checksum.

    Weights are read only by safetensors; every failure is a CheckpointError naming the file and the fix.
    """
    stage_dir = Path(stage_dir)
    config = read_config(stage_dir)
    where = stage_dir / CONFIG
    _check_format(where, config)
    stages = (stage,) if isinstance(stage, str) else stage
    if config.get("stage") not in stages:
        expected = " or ".join(repr(s) for s in stages)
        raise CheckpointError(f"{where}: holds a {config.get('stage')!r} model, expected {expected}; "
                              f"put the {stages[0]} model in {stage_dir}")
    if spec_name is not None and config.get("spec") != spec_name:
        raise CheckpointError(f"{where}: made for the {config.get('spec')!r} spec, expected {spec_name!r}; "
                              f"use models trained for {spec_name!r} (all stages of one model dir share a spec)")
    name, sha256 = _weights_entry(where, config)
    return config, _read_weights(stage_dir / name, sha256, where)


@contextmanager
def describes_weights(stage_dir: str | Path) -> Iterator[None]:
    """Errors while building a model from its config become a CheckpointError naming `stage_dir/config.yaml`."""
    try:
        yield
    except (KeyError, TypeError, ValueError, RuntimeError) as exc:
        detail = " ".join(str(exc).split())[:300]  # load_state_dict lists every mismatched tensor
        raise CheckpointError(f"{Path(stage_dir) / CONFIG}: does not describe the weights beside it "
                              f"({type(exc).__name__}: {detail}); restore the config saved with the model") from None
