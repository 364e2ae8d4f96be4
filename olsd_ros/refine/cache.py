"""The refinement cache: the pipeline's completion of every ground-truth frame's scan, next to the scan's fine
tri-state and the frame's target, as the refinement head trains on them.

Layout of a cache directory:
    <seq>/<frame:06d>.npz   completion uint8 [X, Y, Z] learning ids (the pipeline without a refinement head, at
                            the model dir's default setting, geometry only), visibility uint8 [X, Y, Z] the
                            scan's fine tri-state, target uint8 [X, Y, Z] eval ids (255 = not scored), and
                            in a cache with evidence: evidence uint8 [X, Y, Z, 2] the decoder's confidence
                            (Completion.evidence), which a refinement head with evidence reads; in the cache
                            of a pipeline with front_end_fill: filled bool [X, Y, Z] the voxels the fill added
    index.yaml              upstream: the sha256 of every stage the completions came from, spec, seed, evidence
Frames already cached from the same upstream models are skipped, so a killed build resumes; a cache made from
other models is refused (its completions are not what the pipeline now gives), and so is a cache without
evidence when evidence is asked for.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml
from tqdm import tqdm

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.atomic import atomic_path, write_text
from olsd_ros.data.ssc_dataset import list_voxel_frames, scan_path
from olsd_ros.errors import OlsdError
from olsd_ros.lmscnet.dataset import target_grid
from olsd_ros.options import SamplingOptions
from olsd_ros.refine.pretrained import upstream_checksums

INDEX = "index.yaml"


class RefineCacheError(OlsdError):
    """A refinement cache is missing or was made from other upstream models."""


def read_index(cache: str | Path) -> dict[str, Any]:
    path = Path(cache) / INDEX
    if not path.is_file():
        raise RefineCacheError(f"{cache}: no refinement cache ({INDEX} missing); build it with `olsd train refine` "
                               "and data.model set to the pipeline model dir")
    return yaml.safe_load(path.read_text())


def frame_file(cache: str | Path, sequence: str, frame: int) -> Path:
    return Path(cache) / sequence / f"{frame:06d}.npz"


def has_evidence(index: dict[str, Any]) -> bool:
    """Whether the cache of this index stores the decoder's evidence of every frame."""
    return bool(index.get("evidence", False))


def build_refine_cache(model_dir: str | Path, root: str | Path, sequences: list[str], cache: str | Path,
                       device: torch.device | str = "cpu", seed: int = 0, progress: bool = True,
                       evidence: bool = False) -> None:
    """Complete every ground-truth frame of `sequences` under `root` with the pipeline of `model_dir` (its refine
    head off) and write the cache (module doc), with the decoder's evidence if `evidence`; RefineCacheError if
    `cache` holds completions of other models, or lacks evidence asked for."""
    from olsd_ros.pipeline import CompletionPipeline

    cache, upstream = Path(cache), upstream_checksums(model_dir)
    index = read_index(cache) if (cache / INDEX).is_file() else {"upstream": upstream, "sequences": []}
    if index["upstream"] != upstream:
        raise RefineCacheError(f"{cache}: made from other models than {model_dir} ({INDEX} upstream differs); "
                               "delete it or give data.cache a new folder")
    if index["sequences"] and evidence and not has_evidence(index):
        raise RefineCacheError(f"{cache}: holds no decoder evidence, which this head (model.evidence) reads; "
                               "give data.cache and data.val_cache a new folder")
    known, evidence = index["sequences"], evidence or has_evidence(index)
    index = {"upstream": upstream, "model_dir": str(model_dir), "seed": seed, "evidence": evidence,
             "sequences": sorted({*sequences, *known})}
    write_text(cache / INDEX, yaml.safe_dump(index, sort_keys=False))  # first: frames are never left unowned
    frames = [f for f in list_voxel_frames(root, sequences) if not frame_file(cache, f.sequence, f.frame).is_file()]
    if frames:
        pipeline = CompletionPipeline.from_pretrained(model_dir, str(device))
        opts = SamplingOptions(0, 0, seed=seed)
        for f in tqdm(frames, desc=f"refine cache {cache.name}", disable=not progress, dynamic_ncols=True):
            xyz = sk.read_scan(scan_path(f))[:, :3]
            c = pipeline.complete(xyz, None, opts, refine=False, evidence=evidence)
            if c.visibility is None:  # no point inside the volume: nothing to refine
                continue
            arrays = {"completion": c.grid, "visibility": c.visibility, "target": target_grid(f, pipeline.spec)}
            if evidence:
                arrays["evidence"] = c.evidence
            if c.filled is not None:
                arrays["filled"] = c.filled
            path = frame_file(cache, f.sequence, f.frame)
            with atomic_path(path) as tmp, open(tmp, "wb") as out:
                np.savez_compressed(out, **arrays)
