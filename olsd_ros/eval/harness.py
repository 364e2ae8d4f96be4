"""Offline evaluation (`olsd eval`): every frame of a sequence or bag through a method, scored and timed.

Methods: olsd_ros/eval/predictors.py (`olsd`, `scan`, `lmscnet`). The label-less scan baseline knows occupancy
only: its voxels are scored as one placeholder class, so only completion IoU / precision / recall mean anything,
and mIoU and per-class IoU are reported as null.

Outputs under OUT: report.json (after every frame), predictions/*.npz, results/ (mcap bag of the node's
output topics), frame_NNNNNN.png (input | prediction | truth, every `png_every`-th evaluated frame).
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable, Iterator
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from olsd_ros.errors import DataFormatError, OlsdError, OutputExistsError
from olsd_ros.eval import results
from olsd_ros.eval.metrics import SSCConfusion
from olsd_ros.eval.predictors import check_method, make_predictor
from olsd_ros.eval.report import COMPLETED, FAILED, Report
from olsd_ros.eval.settings import EvalSettings
from olsd_ros.eval.sources import EvalFrame, Truth, frames_with_truth, input_kind, without_near
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.grid.clean import usable
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE


def setting_of(s: EvalSettings) -> dict[str, Any]:
    """The report's `setting`: what determines the scores (sampling options only for olsd)."""
    olsd, learned = s.method == "olsd", s.method != "scan"
    return {
        "input": str(Path(s.input).resolve()), "input_kind": input_kind(s.input), "method": s.method,
        "model": str(Path(s.model).resolve()) if learned and s.model else None,
        "preset": None if learned else s.preset,
        "structure_steps": s.structure_steps if olsd else None, "latent_steps": s.latent_steps if olsd else None,
        "mask_mode": s.mask_mode if olsd else None, "keep_observed": s.keep_observed if olsd else None,
        "conditioning": s.conditioning if olsd else None, "guidance": s.guidance if olsd else None,
        "segment": s.segment if olsd else None, "refine": s.refine if olsd else None,
        "min_seen": s.min_seen if olsd else None,
        "structure": s.structure,
        "seed": s.seed if olsd else None, "num_samples": s.num_samples if olsd else None,
        "device": s.device if learned else None, "use_labels": s.use_labels, "semantic": s.semantic,
        "max_range": s.max_range, "min_range": s.min_range, "frames": s.frames,
        **{k: v for k, v in asdict(s.source).items() if k != "max_range"},
    }


def within_structure(grid: np.ndarray, structure: np.ndarray, spec: SceneSpec) -> np.ndarray:
    """grid uint8 [X, Y, Z] emptied outside the occupied cells of structure bool [cx, cy, cz]."""
    return np.where(vz.cell_voxels(structure, spec), grid, np.uint8(0))


def scored_grid(grid: np.ndarray, semantic: bool) -> np.ndarray:
    """What the metric sees: unknown-class voxels (255) are empty for a semantic method, else a placeholder 1."""
    return np.where(grid == IGNORE, np.uint8(0 if semantic else 1), grid)


def _prepare_out(s: EvalSettings) -> Path:
    out = Path(s.out)
    report = out / "report.json"
    if report.exists() and not (s.resume or s.overwrite):
        raise OutputExistsError(f"{report} exists; pass --resume to continue that run or --overwrite to redo it")
    if s.overwrite and not s.resume:
        report.unlink(missing_ok=True)
        for sub in ("predictions", "results"):
            shutil.rmtree(out / sub, ignore_errors=True)
        for png in out.glob("frame_*.png"):
            png.unlink()
    out.mkdir(parents=True, exist_ok=True)
    return out


def _timed(stream: Iterator[tuple[EvalFrame, Truth | None]]) -> Iterator[tuple[EvalFrame, Truth | None, float]]:
    """The stream's items with the ms spent reading each (input and ground truth)."""
    while True:
        t0 = time.perf_counter()
        try:
            frame, truth = next(stream)
        except StopIteration:
            return
        yield frame, truth, (time.perf_counter() - t0) * 1e3


class Harness:
    """Runs one evaluation: `run()` returns the summary; `on_frame(record)` is called after each new frame."""

    def __init__(self, s: EvalSettings, on_frame: Callable[[dict[str, Any]], None] | None = None,
                 progress: bool = True) -> None:
        self.s, self.on_frame, self.progress = s, on_frame, progress
        check_method(s.method)
        self.out = _prepare_out(s)
        self.predictor = make_predictor(s)
        self.spec = self.predictor.spec
        names, setting, path = self.spec.taxonomy.class_names, setting_of(s), self.out / "report.json"
        resume = s.resume and path.exists()
        self.report = Report.resume(path, setting, names) if resume else Report(path, setting, names)

    def run(self) -> dict[str, Any]:
        s, done = self.s, self.report.done()
        stream = frames_with_truth(s.input, self.spec, s.source, s.frames)
        try:
            for position, (frame, truth, read_ms) in enumerate(_timed(stream)):
                if frame.index in done:
                    continue
                record, confusion, split = self._frame(frame, truth, read_ms, position)
                self.report.add(record, confusion, split)
                self._print(record)
                if self.on_frame is not None:
                    self.on_frame(record)
        finally:
            if self.report.frames:  # also after an interruption: the bag holds the frames done so far
                self.report.save()
                completed = [f for f in self.report.frames if f["status"] == COMPLETED]
                results.write_results_bag(self.out, completed, self.spec)
        return self.report.summary()

    def _structure(self, truth: Truth | None) -> np.ndarray | None:
        """--structure truth: the ground truth's coarse occupancy bool [cx, cy, cz] (None for predicted)."""
        if self.s.structure == "predicted":
            return None
        if truth is None:
            raise DataFormatError("--structure truth needs ground truth for every frame, this one has none")
        return vz.grid_structure(truth.target, self.spec)

    def _labels(self, frame: EvalFrame) -> np.ndarray | None:
        if not self.s.use_labels:
            return None
        if frame.labels is None:
            raise DataFormatError("--use-labels, but the scan has no point labels")
        return self.spec.taxonomy.to_learning(frame.labels, f"frame {frame.index} labels")

    def _frame(self, frame: EvalFrame, truth: Truth | None, read_ms: float,
               position: int) -> tuple[dict[str, Any], SSCConfusion | None, dict[str, SSCConfusion] | None]:
        frame = without_near(frame, self.s.min_range)  # every method and the scoring see the same scan
        record: dict[str, Any] = {"frame": frame.index, "stamp_ns": frame.stamp_ns, "frame_id": frame.frame_id,
                                  "status": FAILED, "reason": None, "iou": None, "miou": None, "timings": {}}
        try:
            labels = self._labels(frame)
            structure = self._structure(truth)
            pred = self.predictor.predict(frame.xyz, labels, structure)
            if structure is not None:
                pred.grid = within_structure(pred.grid, structure, self.spec)
        except (OlsdError, RuntimeError) as exc:
            record["reason"] = f"{type(exc).__name__}: {exc}"
            return record, None, None
        timings = {"read": read_ms, **pred.timings_ms}
        confusion = split = None
        if truth is not None:
            t0 = time.perf_counter()
            confusion, split = self._score(frame, pred.grid, truth)
            scores = confusion.scores()
            record["iou"] = scores["iou_completion"]
            record["miou"] = scores["miou"] if self.s.semantic else None
            timings["score"] = (time.perf_counter() - t0) * 1e3
        t0 = time.perf_counter()
        results.save_prediction(self.out, frame.index, pred.grid)
        if self.s.png_every > 0 and position % self.s.png_every == 0:
            self._png(frame, labels, pred.grid, truth)
        timings["write"] = (time.perf_counter() - t0) * 1e3
        record.update(status=COMPLETED, timings=timings, notes=pred.notes)
        return record, confusion, split

    def _score(self, frame: EvalFrame, grid: np.ndarray, truth: Truth) -> tuple[SSCConfusion,
                                                                               dict[str, SSCConfusion]]:
        """The frame's confusion matrix, and those of the voxels its scan observed (hit or carved, the same for
        every method) and did not."""
        pred, invalid = scored_grid(grid, self.s.semantic), truth.invalid
        confusion = SSCConfusion(self.spec.num_classes)
        confusion.add(pred, truth.target, invalid)
        xyz = frame.xyz[usable(frame.xyz, self.s.max_range)]
        seen = carving.fine_tri_state(xyz, self.spec, self.s.max_range) != carving.UNKNOWN
        split = {}
        for name, skip in (("observed", ~seen), ("unobserved", seen)):
            split[name] = SSCConfusion(self.spec.num_classes)
            split[name].add(pred, truth.target, skip if invalid is None else invalid | skip)
        return confusion, split

    def _png(self, frame: EvalFrame, labels: np.ndarray | None, grid: np.ndarray, truth: Truth | None) -> None:
        from olsd_ros.viz.bev import grid_bev, save_panels, scan_bev

        tax = self.spec.taxonomy
        panels = [("input", scan_bev(frame.xyz, self.spec, tax, labels)), (self.s.method, grid_bev(grid, tax))]
        legend = np.unique(grid)
        if truth is not None:
            panels.append(("truth", grid_bev(truth.target, tax, truth.invalid)))
            legend = np.union1d(legend, np.unique(truth.target))
        save_panels(self.out / f"frame_{frame.index:06d}.png", panels, tax, self.spec, legend)

    def _print(self, record: dict[str, Any]) -> None:
        if not self.progress:
            return
        if record["status"] == FAILED:
            print(f"frame {record['frame']:6d}: failed ({record['reason']})", flush=True)
            return
        score = "unscored" if record["iou"] is None else f"IoU {100 * record['iou']:.1f}" + (
            "" if record["miou"] is None else f" mIoU {100 * record['miou']:.1f}")
        print(f"frame {record['frame']:6d}: {score}, {record['timings']['total']:.0f} ms", flush=True)


def evaluate(s: EvalSettings, on_frame: Callable[[dict[str, Any]], None] | None = None,
             progress: bool = True) -> dict[str, Any]:
    """Run the evaluation described by `s`; returns the report's summary."""
    return Harness(s, on_frame, progress).run()
