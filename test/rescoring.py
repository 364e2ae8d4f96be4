"""The official SSC scores recomputed by hand from an `olsd eval` output folder, independently of
olsd_ros.eval.metrics: the known values the harness and bench tests compare their reports with."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from olsd_ros.data.sequence import SequenceReader
from olsd_ros.eval.results import load_prediction
from olsd_ros.spec import SceneSpec, get_spec

KITTI = get_spec("kitti")


def rescored(out: Path, seq: Path, frames: list[int], semantic: bool = True,
             spec: SceneSpec = KITTI) -> tuple[list[float], float, float]:
    """Per-frame and pooled completion IoU, and pooled mIoU, recomputed by hand from the saved predictions and
    the ground-truth files: voxels with target 255 or .invalid unscored; a predicted 255 (class unknown) is
    empty for a semantic method and occupied for an occupancy-only one."""
    reader, counts, per_frame = SequenceReader(seq), np.zeros((3,)), []
    inter = np.zeros(spec.num_classes)
    union = np.zeros(spec.num_classes)
    for f in frames:
        voxels = reader.voxels(f)
        target = spec.taxonomy.to_learning(voxels["label"]).astype(np.int64)
        target[(target == 0) & (voxels["label"] != 0)] = 255
        keep = target != 255
        if "invalid" in voxels:
            keep &= ~voxels["invalid"].astype(bool)
        pred = load_prediction(out, f).astype(np.int64)
        pred[pred == 255] = 0 if semantic else 1
        p, t = pred[keep], target[keep]
        tp, fp, fn = ((p > 0) & (t > 0)).sum(), ((p > 0) & (t == 0)).sum(), ((p == 0) & (t > 0)).sum()
        per_frame.append(tp / (tp + fp + fn))
        counts += (tp, fp, fn)
        for c in range(1, spec.num_classes):
            inter[c] += ((p == c) & (t == c)).sum()
            union[c] += ((p == c) | (t == c)).sum()
    miou = float(np.mean(inter[1:] / np.maximum(union[1:], 1e-15)))
    return per_frame, float(counts[0] / counts.sum()), miou
