"""Completion study on held-out sequences (issue 4's figures): quality per setting, blending invariants,
semantics on the ground-truth structure, per-stage latency and peak memory. Prints JSON lines, one per setting.

    .venv/bin/python scripts/completion_study.py --model models/kitti --data data/synth_kitti_val \\
        --sequences 00 01 02 --frames 6 [--settings default|full]
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import time
from pathlib import Path

import numpy as np
import torch

from olsd_ros.data.sequence import SequenceReader
from olsd_ros.diffusion import RePaint
from olsd_ros.eval.metrics import SSCConfusion, raw_to_eval
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.pipeline import CompletionPipeline
from olsd_ros.taxonomy import IGNORE

SETTINGS = {
    "default": [dict(mask_mode="occupied", labels=True, steps=10, repaint=False)],
    "full": [dict(mask_mode=m, labels=lab, steps=s, repaint=r)
             for m in ("occupied", "tristate") for lab in (True, False) for s in (10,) for r in (False,)]
    + [dict(mask_mode="occupied", labels=True, steps=s, repaint=False) for s in (20, 50)]
    + [dict(mask_mode="occupied", labels=True, steps=10, repaint=True)],
}


def frames_with_truth(data: Path, sequences: list[str], limit: int):
    for seq in sequences:
        reader = SequenceReader(data / "sequences" / seq)
        for fid in reader.voxel_frame_ids()[:limit]:
            frame = reader.frame(fid)
            if "label" in frame.voxels:
                yield seq, frame


def invariants(pipe: CompletionPipeline, points: np.ndarray, observed: np.ndarray, result, mode: str) -> dict:
    spec = pipe.spec
    hit_cells = vz.coarse_occupancy(observed > 0, spec)
    out = {"observed_cells_kept": float(result.split_grid[hit_cells].mean())}
    if mode == "tristate":
        state = carving.coarse_tri_state(carving.tri_state(points, spec), spec)
        free = state == carving.FREE
        out["free_cells_kept_free"] = float((~result.split_grid[free]).mean()) if free.any() else 1.0
    labeled = (observed > 0) & (observed != IGNORE)
    if labeled.any():
        out["labeled_voxels_class_kept"] = float((result.grid[labeled] == observed[labeled]).mean())
    return out


def run_setting(pipe: CompletionPipeline, frames: list, setting: dict, seed: int) -> dict:
    tax = pipe.spec.taxonomy
    conf, scan_conf = SSCConfusion(tax.num_classes), SSCConfusion(tax.num_classes)
    inv: dict[str, list[float]] = {}
    stages: dict[str, list[float]] = {}
    for _, frame in frames:
        labels = tax.to_learning(frame.labels) if setting["labels"] and frame.labels is not None else None
        result = pipe.complete(frame.scan[:, :3], labels, setting["steps"], setting["steps"], setting["mask_mode"],
                               seed, RePaint(5, 2) if setting["repaint"] else None)
        target = raw_to_eval(frame.voxels["label"], tax)
        invalid = frame.voxels.get("invalid")
        conf.add(result.grid, target, invalid)
        scan_pred = np.where(result.observed == IGNORE, 0, result.observed) if labels is not None else None
        if scan_pred is not None:
            scan_conf.add(scan_pred, target, invalid)
        for k, v in invariants(pipe, frame.scan[:, :3], result.observed, result, setting["mask_mode"]).items():
            inv.setdefault(k, []).append(v)
        for k, v in result.timings_ms.items():
            stages.setdefault(k, []).append(v)
    scores = conf.scores()
    out = {"setting": setting, "frames": len(frames), "iou": scores["iou_completion"], "miou": scores["miou"],
           "invariants": {k: float(np.mean(v)) for k, v in inv.items()},
           "stages_ms": {k: round(statistics.median(v), 1) for k, v in stages.items()}}
    if setting["labels"]:
        s = scan_conf.scores()
        out["scan_alone"] = {"iou": s["iou_completion"], "miou": s["miou"]}
    return out


def semantics_on_truth(pipe: CompletionPipeline, frames: list, seed: int) -> dict:
    """The paper's protocol: stage 2 given the ground-truth coarse occupancy (labels of the scan anchored)."""
    tax = pipe.spec.taxonomy
    conf = SSCConfusion(tax.num_classes)
    for _, frame in frames:
        target = raw_to_eval(frame.voxels["label"], tax)
        given = vz.coarse_occupancy((target > 0) & (target != IGNORE), pipe.spec)
        observed = vz.semantic_grid(frame.scan, tax.to_learning(frame.labels), pipe.spec)
        result = pipe.complete_semantics(given, observed, 10, seed)
        conf.add(result.grid, target, frame.voxels.get("invalid"))
    s = conf.scores()
    return {"setting": "semantics given ground-truth coarse occupancy", "iou": s["iou_completion"], "miou": s["miou"]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--sequences", nargs="+", default=["00"])
    ap.add_argument("--frames", type=int, default=4, help="ground-truth frames per sequence")
    ap.add_argument("--settings", choices=sorted(SETTINGS), default="default")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=0)
    args = ap.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    pipe = CompletionPipeline.from_pretrained(args.model, "cpu")
    frames = list(frames_with_truth(Path(args.data), args.sequences, args.frames))
    t0 = time.perf_counter()
    for setting in SETTINGS[args.settings]:
        print(json.dumps(run_setting(pipe, frames, setting, args.seed)), flush=True)
    print(json.dumps(semantics_on_truth(pipe, frames, args.seed)), flush=True)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps({"peak_rss_mb": round(peak_mb, 1), "wall_s": round(time.perf_counter() - t0, 1)}))


if __name__ == "__main__":
    main()
