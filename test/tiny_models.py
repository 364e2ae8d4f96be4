"""Train tiny VAE, structure and latent models on toy scenes and assemble a pipeline model dir (test fixture)."""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml
from toy_scenes import write_toy_sequences

from olsd_ros.cli.main import main

CONFIGS = Path(__file__).resolve().parents[1] / "olsd_ros" / "configs"


def _train(stage: str, tmp: Path, data: dict, steps: int | None = None, config: str | None = None) -> Path:
    tmp.mkdir(parents=True, exist_ok=True)
    cfg = yaml.safe_load((CONFIGS / f"{config or stage + '_tiny'}.yaml").read_text())
    cfg["out"], cfg["data"] = str(tmp / stage), data
    if steps is not None:
        cfg["train"].update(steps=steps, eval_every=steps, ckpt_every=steps)
    path = tmp / f"{stage}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert main(["train", stage, "--config", str(path), "--no-progress"]) == 0
    return tmp / stage / "model"


def tiny_model_dir(tmp: Path) -> Path:
    """tmp/models/{vae,structure,latent}: tiny models trained a few steps on toy sequences 00 and 01, the
    structure and latent models scan-conditioned, with a segmentation front end and a refinement head trained on
    their completions; tmp/models_blend: unconditional
    structure and latent models and no front end (a model dir from before scan conditioning)."""
    data = write_toy_sequences(tmp / "data", {"00": 4, "01": 2}, scans=True)
    split = {"root": str(data), "train_sequences": ["00"], "val_sequences": ["01"]}
    vae = _train("vae", tmp, split, steps=10)
    structure = _train("structure", tmp, split)
    conditional = _train("structure", tmp / "cond", split, config="structure_tiny_cond")
    latent = _train("latent", tmp, {**split, "vae": str(vae), "cache": str(tmp / "cache")})
    segment = _train("segment", tmp, split)
    latent_cond = _train("latent", tmp / "cond", {**split, "vae": str(vae), "cache": str(tmp / "cache"),
                                                  "segment": str(segment), "condition": str(tmp / "cond_cells"),
                                                  "val_condition": str(tmp / "cond_cells")},
                         config="latent_tiny_cond")
    for name, src in (("vae", vae), ("structure", conditional), ("latent", latent_cond), ("segment", segment)):
        shutil.copytree(src, tmp / "models" / name)
    for name, src in (("vae", vae), ("structure", structure), ("latent", latent)):
        shutil.copytree(src, tmp / "models_blend" / name)
    refine = _train("refine", tmp, {**split, "model": str(tmp / "models"), "cache": str(tmp / "refine_cache"),
                                    "val_cache": str(tmp / "refine_cache"), "crop": [64, 64]})
    shutil.copytree(refine, tmp / "models" / "refine")
    return tmp / "models"
