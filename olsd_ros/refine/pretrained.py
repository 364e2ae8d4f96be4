"""Loading a trained refinement head (`refine/` of a model dir) and applying it to the pipeline's grids."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from olsd_ros.checkpoint import CheckpointError, describes_weights, load_model, read_config
from olsd_ros.config import resolve_device
from olsd_ros.models_dir import carving_margin, front_end_fill, stage_path
from olsd_ros.refine.config import RefineConfig
from olsd_ros.refine.model import RefineHead, observed

STAGE = "refine"
UPSTREAM_STAGES = ("vae", "structure", "latent", "segment")


def upstream_checksums(model_dir: str | Path) -> dict[str, str]:
    """stage -> weights sha256 of the pipeline stages of `model_dir` a completion depends on, and
    `carving_margin` -> its rule where the pipeline does not carve with the default "voxel" rule, and
    `front_end_fill` -> "true" where the front end's completion fills the decoded one (models_dir.front_end_fill)."""
    dirs = {s: stage_path(model_dir, s) for s in UPSTREAM_STAGES}
    out = {s: str(read_config(d)["weights"]["sha256"]) for s, d in dirs.items() if (d / "config.yaml").is_file()}
    margin = carving_margin(model_dir)
    if margin != "voxel":
        out["carving_margin"] = margin
    if front_end_fill(model_dir):
        out["front_end_fill"] = "true"
    return out


def load_head(stage_dir: str | Path, spec: str | None = None) -> tuple[RefineHead, dict[str, str]]:
    """(head, upstream: stage -> sha256 of the models whose completions it was trained on) of a refine stage
    dir; CheckpointError when it does not load."""
    meta, state = load_model(stage_dir, STAGE, spec)
    with describes_weights(Path(stage_dir)):
        model = {k: v for k, v in meta["model"].items() if k not in ("upstream", "class_weights")}
        head = RefineConfig.from_dict(model).build()
        head.load_state_dict(state)
    return head, dict(meta["model"].get("upstream", {}))


class Refiner:
    """A trained head of one spec; `upstream`: stage -> sha256 of the models whose completions it was trained on."""

    def __init__(self, head: RefineHead, upstream: dict[str, str], device: torch.device) -> None:
        self.head, self.upstream, self.device = head.to(device).eval().requires_grad_(False), upstream, device

    @classmethod
    def from_pretrained(cls, model_dir: str | Path, device: torch.device | str = "cpu",
                        spec: str | None = None) -> Refiner:
        """Load `model_dir/refine` (or the one stages.yaml names); CheckpointError when it does not fit or was
        trained on the completions of other stage models than those of `model_dir`."""
        stage_dir = stage_path(model_dir, STAGE)
        head, upstream = load_head(stage_dir, spec)
        present = upstream_checksums(model_dir)
        changed = sorted(s for s in set(upstream) | set(present) if upstream.get(s) != present.get(s))
        if changed:
            raise CheckpointError(f"{stage_dir}: trained on the completions of other {', '.join(changed)} "
                                  f"than {model_dir} has; retrain it (`olsd train refine --config ...` with "
                                  f"data.model {model_dir}) or remove {stage_dir}")
        return cls(head, upstream, resolve_device(device) if isinstance(device, str) else device)

    @torch.no_grad()
    def apply(self, grids: torch.Tensor, visibility: np.ndarray, evidence: torch.Tensor | None = None) -> torch.Tensor:
        """Refined uint8 [S, X, Y, Z] of grids uint8 [S, X, Y, Z] (observation applied) given the scan's fine
        tri-state uint8 [X, Y, Z] and, for a head that reads it, the decoder's evidence uint8 [S, X, Y, Z, 2]:
        carved voxels empty, hit voxels occupied."""
        g = grids.to(self.device)
        v = torch.from_numpy(np.ascontiguousarray(visibility)).to(self.device)[None].expand_as(g)
        e = evidence.to(self.device) if self.head.evidence and evidence is not None else None
        return observed(self.head.refine(g, v, e), g, v).to(grids.device)
