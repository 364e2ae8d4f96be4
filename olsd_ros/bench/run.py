"""`olsd bench`: run every evaluation job of the config, the generation and sparse-vs-dense measurements,
then merge everything into OUT/bench.json, OUT/bench.md and OUT/<scene>_grid.png.

Interrupting is safe: each job keeps its own resumable report and is marked done only when it ended, the
extras are written atomically when measured; `--resume` continues, `--overwrite` starts again, and without
either an existing OUT is refused, so results of two runs are never mixed.
"""

from __future__ import annotations

import datetime
import json
import math
import os
import platform
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from olsd_ros.bench import jobs as J
from olsd_ros.bench.config import BenchConfig, check_paths
from olsd_ros.bench.pictures import grid_picture
from olsd_ros.bench.report import markdown, merged_row
from olsd_ros.data.atomic import atomic_path
from olsd_ros.errors import OutputExistsError
from olsd_ros.models_dir import stage_path

GRID_ROWS = ("olsd {default}", "lmscnet")


def prepare_out(out: Path, resume: bool, overwrite: bool) -> None:
    if (out / "jobs").exists() and not (resume or overwrite):
        raise OutputExistsError(f"{out} holds an earlier benchmark; pass --resume to continue it or --overwrite "
                                "to start again")
    if overwrite and not resume:
        for sub in ("jobs", "extras"):
            shutil.rmtree(out / sub, ignore_errors=True)
        for f in (*out.glob("bench.*"), *out.glob("*_grid.png")):
            f.unlink()
    (out / "extras").mkdir(parents=True, exist_ok=True)


def run_jobs(out: Path, jobs: list[J.Job], threads: int, progress: bool) -> list[dict[str, Any]]:
    """Run the jobs not done yet, with a progress bar; returns their records."""
    from tqdm import tqdm

    todo = [j for j in jobs if not J.is_done(out, j)]
    J.warm_page_cache([j.input for j in todo])  # else the first row alone pays the cold disk in its latency
    records = []
    bar = tqdm(todo, desc="bench jobs", unit="job", disable=not progress)
    for job in bar:
        bar.set_postfix_str(job.key)
        rec = J.run_job(out, job, threads, png_every=0)
        if rec["rc"] != 0:
            tqdm.write(f"{job.key}: exit {rec['rc']} (some frames failed or the run stopped); "
                       f"see {J.job_dir(out, job) / 'eval.log'}")
        records.append(rec)
    return records


def cached_extra(out: Path, name: str, measure: Callable[[], dict[str, Any]]) -> dict[str, Any]:
    """OUT/extras/<name>.json if measured before, else measure() written atomically."""
    path = out / "extras" / f"{name}.json"
    if path.is_file():
        return json.loads(path.read_text())
    result = measure()
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(result, indent=1))
    return result


def model_sizes(cfg: BenchConfig, scenes: tuple[str, ...]) -> dict[str, dict[str, dict[str, float]]]:
    """scene -> stage -> {params, mb}: parameter count and file size (MB) of every shipped model stage."""
    from safetensors import safe_open

    sizes: dict[str, dict[str, dict[str, float]]] = {}
    for name in scenes:
        root = Path(cfg.scene(name).models)
        for stage in ("vae", "structure", "latent", "segment", "refine", "lmscnet"):
            path = stage_path(root, stage) / "model.safetensors"
            if path.is_file():
                with safe_open(str(path), "pt") as f:
                    params = sum(math.prod(f.get_slice(k).get_shape()) for k in f.keys())
                sizes.setdefault(name, {})[stage] = {"params": params, "mb": round(path.stat().st_size / 1e6, 2)}
    return sizes


def machine() -> str:
    return f"{platform.machine()}, {os.cpu_count()} CPU threads, Python {platform.python_version()}"


def rows_of(cfg: BenchConfig, out: Path, jobs: list[J.Job]) -> dict[str, dict[str, dict[str, Any]]]:
    """scene -> row name -> merged row, in plan order."""
    groups: dict[str, dict[str, list[J.Job]]] = {}
    for job in jobs:
        groups.setdefault(job.scene, {}).setdefault(job.entry, []).append(job)
    return {scene: {entry: merged_row(out, js) for entry, js in entries.items()} for scene, entries in groups.items()}


def write_results(out: Path, bench: dict[str, Any]) -> str:
    with atomic_path(out / "bench.json") as tmp:
        tmp.write_text(json.dumps(bench, indent=1))
    text = markdown(bench)
    with atomic_path(out / "bench.md") as tmp:
        tmp.write_text(text)
    return text


def benchmark(cfg: BenchConfig, config_path: str, out: Path, scenes: tuple[str, ...], resume: bool = False,
              overwrite: bool = False, extras: bool = True, progress: bool = True,
              evaluations: bool = True) -> dict[str, Any]:
    """Run the benchmark of `scenes` (`evaluations` False: the extras alone); returns bench.json's content."""
    notes = check_paths(cfg, scenes)
    prepare_out(out, resume, overwrite)
    bench: dict[str, Any] = {"created": datetime.datetime.now().isoformat(timespec="seconds"), "machine": machine(),
                             "config": config_path, "scenes": list(scenes), "notes": notes,
                             "model_sizes": model_sizes(cfg, scenes), "rows": {}}
    if evaluations:
        with_lmscnet = {n: (Path(cfg.scene(n).lmscnet) / "config.yaml").is_file() for n in scenes}
        jobs = J.plan(cfg, scenes, with_lmscnet)
        run_jobs(out, jobs, cfg.threads, progress)
        bench["rows"] = rows_of(cfg, out, jobs)
        rows = [r.format(default=cfg.default) for r in GRID_ROWS]
        bench["pictures"] = {n: grid_picture(n, out, jobs, rows) for n in scenes}
    if extras:
        from olsd_ros.bench.extras import generation, sparse_vs_dense

        bench["generation"] = {n: cached_extra(out, f"{n}_generation", lambda n=n: generation(cfg, n, progress))
                               for n in scenes}
        bench["sparse_vs_dense"] = {n: cached_extra(out, f"{n}_sparse_vs_dense",
                                                    lambda n=n: sparse_vs_dense(cfg, n)) for n in scenes}
    write_results(out, bench)
    return bench
