"""Stage 1 alone on held-out scans: coarse-cell IoU of completions against the ground truth's split grid.

For each ground-truth frame of the sequences, the scan's coarse evidence conditions and / or is blended into the
structure model (the pipeline's `conditioning` modes), the hit cells are set occupied (as the pipeline does),
and the cells are scored: IoU = |pred & truth| / |pred | truth| over all frames, and ms per scan.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import torch

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.ssc_dataset import list_voxel_frames, read_scene, scan_path
from olsd_ros.grid import carving
from olsd_ros.spec import SceneSpec
from olsd_ros.structure.condition import coarse_state_of_scan, scan_features
from olsd_ros.structure.dataset import split_signal
from olsd_ros.structure.masks import condition_from_state
from olsd_ros.structure.model import StructureModel

Frame = tuple[torch.Tensor, np.ndarray, np.ndarray]


def held_out_frames(root: str | Path, sequences: Sequence[str], spec: SceneSpec,
                    margin: str = "voxel") -> list[Frame]:
    """(truth split bool [cx, cy, cz], coarse tri-state, scan features) of every ground-truth frame, carved with
    `margin` (grid.carving.MARGINS)."""
    out = []
    for f in list_voxel_frames(root, list(sequences)):
        points = sk.read_scan(scan_path(f))[:, :3]
        labels = read_scene(f.label_path, spec)
        state = coarse_state_of_scan(points, spec, margin=margin)
        out.append((split_signal(torch.from_numpy(labels), spec), state, scan_features(points, spec, 80.0, state)))
    return out


def coarse_iou(model: StructureModel | None, frames: list[Frame], mode: str, steps: int,
               guidance: float = 1.0, seed: int = 0) -> tuple[float, float]:
    """(IoU, ms per scan) of stage 1 in `mode` (learned, blend, both; None model: the scan's hit cells alone)."""
    inter = union = 0
    seconds = 0.0
    for k, (truth, state, features) in enumerate(frames):
        hits = torch.from_numpy(state == carving.OCCUPIED)
        t0 = time.perf_counter()
        if model is None:
            pred = hits
        else:
            x_ref, mask = condition_from_state(state, "tristate") if mode in ("blend", "both") else (None, None)
            cond = torch.from_numpy(features)[None] if mode in ("learned", "both") else None
            gen = torch.Generator(device=model.device).manual_seed(seed + k)
            pred = model.complete(x_ref, mask, steps, generator=gen, cond=cond, guidance=guidance)[0].cpu() | hits
        seconds += time.perf_counter() - t0
        inter += int((pred & truth).sum())
        union += int((pred | truth).sum())
    return inter / max(union, 1), 1e3 * seconds / max(len(frames), 1)
