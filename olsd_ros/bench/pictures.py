"""The benchmark's picture grid: for the first GT frame of each held-out sequence, input / rows / truth."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from olsd_ros.bench.jobs import Job, job_dir
from olsd_ros.eval.results import load_prediction, prediction_path
from olsd_ros.eval.sources import SourceOptions, frames_with_truth
from olsd_ros.spec import get_spec


def grid_picture(scene: str, out: Path, jobs: list[Job], rows: list[str]) -> str | None:
    """Write OUT/<scene>_grid.png: one line per held-out sequence (input, each of `rows` that has a
    prediction for that frame, truth); returns its path, or None when no job of the scene has predictions."""
    from olsd_ros.viz.bev import grid_bev, save_panel_grid, scan_bev

    spec = get_spec(scene)
    tax = spec.taxonomy
    by_input: dict[str, dict[str, Job]] = {}
    for job in jobs:
        if job.scene == scene and job.entry in rows:
            by_input.setdefault(job.input, {})[job.entry] = job
    lines, legend = [], np.zeros(0, dtype=np.uint8)
    for seq, entries in by_input.items():
        frame, truth = next(iter(frames_with_truth(seq, spec, SourceOptions(), 1)))
        labels = None if frame.labels is None else tax.to_learning(frame.labels, "scan labels")
        panels = [(f"input {Path(seq).name}/{frame.index:06d}", scan_bev(frame.xyz, spec, tax, labels))]
        for name in rows:
            job = entries.get(name)
            if job is not None and prediction_path(job_dir(out, job), frame.index).is_file():
                grid = load_prediction(job_dir(out, job), frame.index)
                panels.append((name, grid_bev(grid, tax)))
                legend = np.union1d(legend, np.unique(grid))
        panels.append(("truth", grid_bev(truth.target, tax, truth.invalid)))
        if len(panels) > 2:
            lines.append(panels)
    lines = [p for p in lines if len(p) == max(len(q) for q in lines)]
    if not lines:
        return None
    path = out / f"{scene}_grid.png"
    save_panel_grid(path, lines, tax, spec, legend)
    return str(path)
