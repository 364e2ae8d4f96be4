"""`OUT/report.json` of an evaluation run: per-frame records, the accumulated confusion matrix, the summary.

The report is rewritten atomically after every frame, with the confusion matrix of the official metric
summed over the scored frames, so an interrupted run resumes from it with every frame counted once. Two more
matrices split the scored voxels by what the frame's scan saw (`SPLITS`): `observed` (hit or ray-carved by
the scan) and `unobserved` (the rest: what completion, not copying, must get right).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from olsd_ros.data.atomic import write_text
from olsd_ros.errors import OlsdError
from olsd_ros.eval.metrics import SSCConfusion

COMPLETED, FAILED = "completed", "failed"
RESUME_IGNORES = ("frames",)
SPLITS = ("observed", "unobserved")
"""Setting keys that may differ on --resume (a run can be extended to more frames)."""


class Report:
    """Frames done so far, the confusion matrix over the scored ones and the run's setting."""

    def __init__(self, path: Path, setting: dict[str, Any], class_names: tuple[str, ...]) -> None:
        self.path, self.setting, self.class_names = path, setting, class_names
        self.frames: list[dict[str, Any]] = []
        self.confusion = SSCConfusion(len(class_names))
        self.splits = {name: SSCConfusion(len(class_names)) for name in SPLITS}

    @classmethod
    def read(cls, path: Path, class_names: tuple[str, ...]) -> Report:
        """The report written at `path` (frames, confusion matrices and setting)."""
        data = json.loads(path.read_text())
        report = cls(path, data["summary"]["setting"], class_names)
        report.frames = data["frames"]
        report.confusion.matrix = np.asarray(data["confusion"], dtype=np.int64)
        for name, matrix in data.get("split_confusion", {}).items():
            report.splits[name].matrix = np.asarray(matrix, dtype=np.int64)
        return report

    @classmethod
    def resume(cls, path: Path, setting: dict[str, Any], class_names: tuple[str, ...]) -> Report:
        """The report at `path`, which must have been written with the same setting (but `frames`)."""
        report = cls.read(path, class_names)
        diff = setting_diff(report.setting, setting, RESUME_IGNORES)
        if diff:
            raise OlsdError(f"{path}: --resume with a different setting ({', '.join(diff)}); "
                            "use the same options or another --out")
        report.setting = setting
        return report

    def absorb(self, other: Report) -> None:
        """Add another report's frames and confusion matrices to this one (in memory; `save` writes)."""
        self.frames += other.frames
        self.confusion.matrix += other.confusion.matrix
        for name, confusion in other.splits.items():
            self.splits[name].matrix += confusion.matrix

    def done(self) -> set[int]:
        return {f["frame"] for f in self.frames}

    def add(self, record: dict[str, Any], frame_confusion: SSCConfusion | None,
            split: dict[str, SSCConfusion] | None = None) -> None:
        """Record a frame (and add its confusion matrix and its `SPLITS` matrices), then rewrite the report."""
        if frame_confusion is not None:
            self.confusion.matrix += frame_confusion.matrix
        for name, confusion in (split or {}).items():
            self.splits[name].matrix += confusion.matrix
        self.frames.append(record)
        self.save()

    def save(self) -> None:
        data = {"summary": self.summary(), "frames": self.frames, "confusion": self.confusion.matrix.tolist(),
                "split_confusion": {k: c.matrix.tolist() for k, c in self.splits.items()}}
        write_text(self.path, json.dumps(data, indent=1) + "\n")

    def summary(self) -> dict[str, Any]:
        completed = [f for f in self.frames if f["status"] == COMPLETED]
        scored = [f for f in completed if f["iou"] is not None]
        out: dict[str, Any] = {
            "frames": len(self.frames), "completed": len(completed), "failed": len(self.frames) - len(completed),
            "scored": len(scored), "iou": None, "miou": None, "precision": None, "recall": None,
            "per_class_iou": None,
        }
        if scored:
            scores = self.confusion.scores(self.class_names)
            out.update(iou=scores["iou_completion"], precision=scores["precision"], recall=scores["recall"])
            if self.setting["semantic"]:
                out["miou"] = scores["miou"]
                out["per_class_iou"] = {n: scores[f"iou_{n}"] for n in self.class_names[1:]}
            for name, confusion in self.splits.items():
                if confusion.matrix.any():
                    part = confusion.scores()
                    out[name] = {"iou": part["iou_completion"],
                                 "miou": part["miou"] if self.setting["semantic"] else None,
                                 "voxels": int(confusion.matrix.sum())}
        totals = [f["timings"]["total"] for f in completed]
        out["latency_ms"] = {"median": _percentile(totals, 50), "p90": _percentile(totals, 90)}
        stages = dict.fromkeys(s for f in completed for s in f["timings"])  # in pipeline order
        out["stages_ms"] = {s: _percentile([f["timings"][s] for f in completed if s in f["timings"]], 50)
                            for s in stages}
        out["setting"] = self.setting
        return out


def setting_diff(a: dict[str, Any], b: dict[str, Any], ignores: tuple[str, ...]) -> list[str]:
    """The setting keys, but `ignores`, whose values differ between two runs' settings (sorted)."""
    return sorted(k for k in a.keys() | b.keys() if k not in ignores and a.get(k) != b.get(k))


POOL_IGNORES = ("input", "frames", "ground_truth")
"""Setting keys that may differ between the runs `pooled` adds up (one run per sequence of a held-out set)."""


def pooled(paths: list[Path], class_names: tuple[str, ...]) -> Report:
    """One report of several runs' report.json (frames and confusion matrices summed, in memory); OlsdError when
    one is missing, has another class count, or was run with another setting (method, model, options)."""
    reports = []
    for path in paths:
        if not path.is_file():
            raise OlsdError(f"{path}: no report.json; give the --out folders of finished `olsd eval` runs")
        reports.append(Report.read(path, class_names))
        if reports[-1].confusion.matrix.shape[0] != len(class_names):
            raise OlsdError(f"{path}: {reports[-1].confusion.matrix.shape[0]} classes, the preset has "
                            f"{len(class_names)}; give the --preset of its models")
    for path, report in zip(paths[1:], reports[1:], strict=True):
        diff = setting_diff(reports[0].setting, report.setting, POOL_IGNORES)
        if diff:
            raise OlsdError(f"{path}: run with another setting than {paths[0]} ({', '.join(diff)}); pool runs of "
                            "one method and model only")
    merged = reports[0]
    for report in reports[1:]:
        merged.absorb(report)
    return merged


def _percentile(values: list[float], q: float) -> float | None:
    return float(np.percentile(values, q)) if values else None


def _fmt(value: float | None, scale: float = 100.0, unit: str = "") -> str:
    return "-" if value is None else f"{value * scale:.1f}{unit}"


def summary_table(summary: dict[str, Any]) -> str:
    """A plain-text table of the summary: IoU, mIoU, per-class IoU, latency, stage medians."""
    s = summary
    rows = [
        ("frames", f"{s['frames']} ({s['completed']} completed, {s['failed']} failed, {s['scored']} scored)"),
        ("method", str(s["setting"]["method"])),
        ("IoU (completion) %", _fmt(s["iou"])),
        ("mIoU %", _fmt(s["miou"]) + ("" if s["setting"]["semantic"] else "  (no semantics: IoU only)")),
        ("precision / recall %", f"{_fmt(s['precision'])} / {_fmt(s['recall'])}"),
    ]
    for name in SPLITS:
        if s.get(name):
            rows.append((f"{name} voxels IoU / mIoU %", f"{_fmt(s[name]['iou'])} / {_fmt(s[name]['miou'])}"))
    for name, value in (s["per_class_iou"] or {}).items():
        rows.append((f"  IoU {name} %", _fmt(value)))
    lat = s["latency_ms"]
    rows.append(("latency ms median / p90", f"{_fmt(lat['median'], 1.0)} / {_fmt(lat['p90'], 1.0)}"))
    for stage, value in s["stages_ms"].items():
        rows.append((f"  {stage} ms (median)", _fmt(value, 1.0)))
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)
