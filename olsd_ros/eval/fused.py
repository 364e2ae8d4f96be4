"""`olsd eval SEQ --fused`: a whole sequence through the node's fusion code (olsd_ros.fusion), the final maps
scored against ground truth accumulated in the odometry frame.

Three maps see the same scans at the same poses: the method's completions fused (`fused <method>`), the raw
scans fused (hits occupied, carved free, nothing else: what octomap would hold; occupancy only), and the ground
truth: the voxels/*.label frames of the sequence (or, without any, its labeled scans) fused as observations.
`fuse_every` N > 1 fuses only every N-th scan into the first two, so the truth holds space they never saw
(needed where the truth comes from the same scans, as on the real sample). Scored: the voxels of the final
window the truth has evidence for. Also reported: the per-scan completions scored against their own frame's
truth (the usual `olsd eval` figure) on the same run.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from olsd_ros.data.sequence import SequenceReader
from olsd_ros.errors import DataFormatError
from olsd_ros.eval.harness import scored_grid
from olsd_ros.eval.metrics import SSCConfusion
from olsd_ros.eval.predictors import make_predictor
from olsd_ros.eval.settings import EvalSettings
from olsd_ros.eval.sources import input_kind, label_truth, sequence_frames, without_near
from olsd_ros.fusion.mapper import Mapper
from olsd_ros.fusion.voxel_map import FusionConfig
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.grid.clean import clean_points
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE

RAW = "fused raw scans"


def _observation_of_truth(target: np.ndarray, invalid: np.ndarray | None) -> np.ndarray:
    """Tri-state of a ground-truth frame: the voxels the official metric scores, labeled ones occupied, empty
    ones free; unscored (target 255 or .invalid) unknown."""
    scored = target != IGNORE
    if invalid is not None:
        scored &= ~invalid
    state = np.full(target.shape, carving.UNKNOWN, np.uint8)
    state[scored & (target == 0)] = carving.FREE
    state[scored & (target > 0)] = carving.OCCUPIED
    return state


def _scores(confusion: SSCConfusion, spec: SceneSpec, semantic: bool) -> dict[str, Any]:
    s = confusion.scores(spec.taxonomy.class_names)
    return {"iou": s["iou_completion"], "miou": s["miou"] if semantic else None, "precision": s["precision"],
            "recall": s["recall"], "voxels": int(confusion.matrix.sum())}


def evaluate_fused(s: EvalSettings, fuse_every: int = 1, progress: bool = True) -> dict[str, Any]:
    """Run the sequence `s.input` through fusion; writes OUT/fused.json and OUT/fused.png, returns the rows."""
    if input_kind(s.input) != "sequence":
        raise DataFormatError(f"{s.input}: --fused needs a SemanticKITTI sequence folder (poses.txt gives the poses)")
    if fuse_every < 1:
        raise DataFormatError(f"--fuse-every must be >= 1, got {fuse_every}")
    predictor = make_predictor(s)
    spec = predictor.spec
    reader = SequenceReader(s.input, spec.grid)
    voxel_truth = [f for f in reader.frame_ids if (reader.root / "voxels" / f"{f:06d}.label").is_file()]
    frame_ids = reader.frame_ids[: s.frames] if s.frames else reader.frame_ids
    config = FusionConfig(voxel=spec.voxel_size)
    maps = {f"fused {s.method}": Mapper(spec, config),
            RAW: Mapper(spec, FusionConfig(voxel=spec.voxel_size, completed=0.0, completed_free=0.0)),
            "truth": Mapper(spec, FusionConfig(voxel=spec.voxel_size, completed=0.0, completed_free=0.0))}
    per_scan, fuse_ms, t0 = SSCConfusion(spec.num_classes), [], time.perf_counter()
    for frame in tqdm(sequence_frames(reader, frame_ids), total=len(frame_ids), desc="fused eval",
                      unit="scan", disable=not progress):
        frame = without_near(frame, s.min_range)
        clean = clean_points(frame.xyz, s.max_range)
        seen = carving.fine_tri_state(clean.xyz, spec, s.max_range)
        labels = None if frame.labels is None else spec.taxonomy.to_learning(frame.labels)[clean.keep]
        if frame.index in voxel_truth:
            truth = label_truth(reader, frame.index, spec)
            maps["truth"].add(np.where(truth.target == IGNORE, 0, truth.target).astype(np.uint8),
                              _observation_of_truth(truth.target, truth.invalid), frame.stamp_ns, frame.pose)
        elif not voxel_truth and labels is not None:
            maps["truth"].add(vz.semantic_grid(clean.xyz, labels, spec), seen, frame.stamp_ns, frame.pose)
        if frame.index % fuse_every:
            continue
        pred = predictor.predict(frame.xyz, labels if s.use_labels else None)
        if frame.index in voxel_truth:
            per_scan.add(scored_grid(pred.grid, s.semantic), truth.target, truth.invalid)
        t1 = time.perf_counter()
        maps[f"fused {s.method}"].add(pred.grid, seen, frame.stamp_ns, frame.pose)
        fuse_ms.append((time.perf_counter() - t1) * 1e3)
        raw = np.where(seen == carving.OCCUPIED, np.uint8(IGNORE), np.uint8(0))
        maps[RAW].add(raw, seen, frame.stamp_ns, frame.pose)
    if maps["truth"].stats.fused == 0:
        raise DataFormatError(f"{s.input}: no ground truth to fuse (neither voxels/*.label nor labeled scans)")
    return _score_maps(s, spec, maps, per_scan, bool(voxel_truth), fuse_every, fuse_ms, time.perf_counter() - t0)


def _score_maps(s: EvalSettings, spec: SceneSpec, maps: dict[str, Mapper], per_scan: SSCConfusion,
                voxel_truth: bool, fuse_every: int, fuse_ms: list[float], seconds: float) -> dict[str, Any]:
    ours = maps[f"fused {s.method}"].map
    lower, shape = ours.origin, tuple(int(n) for n in ours.size)
    target, known = maps["truth"].map.dense(lower, shape)
    rows: dict[str, Any] = {}
    grids = {}
    for name in (f"fused {s.method}", RAW):
        grid, _ = maps[name].map.dense(lower, shape)
        semantic = s.semantic and name != RAW
        confusion = SSCConfusion(spec.num_classes)
        confusion.add(scored_grid(grid, semantic), np.where(known, target, IGNORE))
        rows[name] = _scores(confusion, spec, semantic)
        grids[name] = grid
    if per_scan.matrix.sum():
        rows[f"per-scan {s.method}"] = _scores(per_scan, spec, s.semantic)
    stats = maps[f"fused {s.method}"].stats
    result = {"input": s.input, "method": s.method, "model": s.model, "fuse_every": fuse_every,
              "truth": "voxels/*.label frames" if voxel_truth else "labeled scans", "window_voxels": list(shape),
              "scored_voxels": int(known.sum()), "scans_fused": stats.fused, "seconds": seconds,
              "fusion_ms_median": float(np.median(fuse_ms)) if fuse_ms else None,
              "map_mb": ours.config.nbytes / 2**20, "rows": rows}
    out = Path(s.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "fused.json").write_text(json.dumps(result, indent=2))
    _picture(out / "fused.png", spec, grids, target, known, ours.bounds())
    return result


def _picture(path: Path, spec: SceneSpec, grids: dict[str, np.ndarray], target: np.ndarray, known: np.ndarray,
             bounds: tuple[np.ndarray, np.ndarray]) -> None:
    from olsd_ros.viz.bev import grid_bev, save_panels

    tax = spec.taxonomy
    panels = [(name, grid_bev(grid, tax)) for name, grid in grids.items()]
    panels.append(("truth", grid_bev(target, tax, ~known)))
    legend = np.union1d(np.unique(target), np.unique(np.concatenate([np.unique(g) for g in grids.values()])))
    save_panels(path, panels, tax, spec, legend, bounds)


def fused_table(result: dict[str, Any]) -> str:
    """The rows of `evaluate_fused` as a Markdown table."""
    def pct(v: float | None) -> str:
        return "-" if v is None else f"{100 * v:.1f}"

    lines = [f"{result['input']}: {result['scans_fused']} scans fused (every {result['fuse_every']}), truth from "
             f"{result['truth']}, {result['scored_voxels']} voxels scored, fusion {result['fusion_ms_median']:.0f} ms "
             f"median per scan, map {result['map_mb']:.0f} MB",
             "", "| map | IoU % | mIoU % | precision % | recall % |", "|---|---|---|---|---|"]
    for name, r in result["rows"].items():
        lines.append(f"| {name} | {pct(r['iou'])} | {pct(r['miou'])} | {pct(r['precision'])} | {pct(r['recall'])} |")
    return "\n".join(lines)
