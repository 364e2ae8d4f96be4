"""The benchmark's evaluation jobs: each one `olsd eval` run in its own process, timed and memory-measured.

A job is one (scene, entry, sequence) evaluation. It runs as a child process so that its peak resident memory
(`ru_maxrss` of that child, from os.wait4) belongs to it alone; it writes OUT/jobs/<key>/report.json (the
eval report, rewritten after every frame) and OUT/jobs/<key>/job.json (argv, exit status, wall time, peak
memory) when it ends. A job whose job.json records the same argv is done; any other is (re)run with
`olsd eval --resume`, which keeps the frames already scored under the same setting and refuses a different one.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from olsd_ros.bench.config import BenchConfig, Scene, Setting
from olsd_ros.data.atomic import atomic_path
from olsd_ros.models_dir import stage_path


@dataclass(frozen=True)
class Job:
    """`key` = group/entry/sequence; `scene` the table group (a preset, or "real"); `preset` the models' scene;
    `entry` names a table row (method, input and setting)."""

    key: str
    scene: str
    preset: str
    entry: str
    input: str
    args: tuple[str, ...]           # `olsd eval` arguments after INPUT --out DIR

    def argv(self, out: Path) -> list[str]:
        return [sys.executable, "-m", "olsd_ros.cli.main", "eval", self.input, "--out", str(out), *self.args]


def _olsd(scene: Scene, setting: Setting, *extra: str) -> tuple[str, ...]:
    return ("--model", scene.models, "--structure-steps", str(setting.structure_steps),
            "--latent-steps", str(setting.latent_steps), *extra)


def _conditional(scene: Scene) -> bool:
    """Whether the scene's structure model is scan-conditioned (its config names condition channels)."""
    config = stage_path(scene.models, "structure") / "config.yaml"
    return config.is_file() and bool((yaml.safe_load(config.read_text()).get("model") or {}).get("condition"))


def scene_entries(cfg: BenchConfig, scene: Scene, with_lmscnet: bool) -> dict[str, tuple[str, ...]]:
    """Table rows of a scene -> their `olsd eval` arguments (without input / out / frames): geometry-only rows
    first (what a LiDAR driver gives), then the rows fed the dataset's point labels ("oracle labels") and the
    ground-truth structure ("oracle structure")."""
    default, quality = cfg.settings[cfg.default], cfg.settings[cfg.quality]
    seed = ("--seed", str(cfg.seed))
    rows: dict[str, tuple[str, ...]] = {f"olsd {cfg.default}": (*_olsd(scene, default), *seed)}
    if _conditional(scene):
        rows[f"olsd {cfg.default}, blend"] = (*_olsd(scene, default, "--conditioning", "blend"), *seed)
        rows[f"olsd {cfg.default}, both"] = (*_olsd(scene, default, "--conditioning", "both"), *seed)
        rows[f"olsd {cfg.default}, guidance 2"] = (*_olsd(scene, default, "--guidance", "2"), *seed)
    if _conditional(scene):  # min-seen acts on the latent blending only (both; blend alone when stage 2 is not)
        rows[f"olsd {cfg.default}, both, min-seen 0.5"] = (*_olsd(scene, default, "--conditioning", "both",
                                                                 "--min-seen", "0.5"), *seed)
    else:
        rows[f"olsd {cfg.default}, min-seen 0.5"] = (*_olsd(scene, default, "--min-seen", "0.5"), *seed)
    if (stage_path(scene.models, "segment") / "config.yaml").is_file():
        rows[f"olsd {cfg.default}, no front end"] = (*_olsd(scene, default, "--no-segment"), *seed)
    if (stage_path(scene.models, "refine") / "config.yaml").is_file():
        rows[f"olsd {cfg.default}, no refine head"] = (*_olsd(scene, default, "--no-refine"), *seed)
    rows[f"olsd {cfg.quality}"] = (*_olsd(scene, quality), *seed)
    rows[f"olsd {cfg.default}, hits only"] = (*_olsd(scene, default, "--mask-mode", "occupied"), *seed)
    rows["scan alone"] = ("--method", "scan", "--preset", scene.name)
    if with_lmscnet:
        rows["lmscnet"] = ("--method", "lmscnet", "--model", scene.lmscnet)
    rows[f"oracle structure: olsd {cfg.default}"] = (*_olsd(scene, default, "--structure", "truth"), *seed)
    rows.update({
        f"oracle labels: olsd {cfg.default}+labels": (*_olsd(scene, default, "--use-labels"), *seed),
        "oracle labels: scan+labels": ("--method", "scan", "--preset", scene.name, "--use-labels"),
        f"oracle structure: olsd {cfg.default}+labels": (*_olsd(scene, default, "--use-labels", "--structure",
                                                                "truth"), *seed),
        "oracle structure: scan+labels": ("--method", "scan", "--preset", scene.name, "--use-labels",
                                          "--structure", "truth"),
    })
    if with_lmscnet:
        rows["oracle structure: lmscnet"] = ("--method", "lmscnet", "--model", scene.lmscnet, "--structure", "truth")
    return rows


def sweep_entries(cfg: BenchConfig, scene: Scene) -> dict[str, tuple[str, ...]]:
    """The sweeps: olsd (geometry only) with both stages at each DDIM step count, and at the default setting
    drawing each count of samples per scan."""
    seed = ("--seed", str(cfg.seed))
    rows = {f"steps {n}": (*_olsd(scene, Setting(n, n)), *seed) for n in cfg.steps_sweep}
    default = cfg.settings[cfg.default]
    rows.update({f"samples {n}": (*_olsd(scene, default, "--num-samples", str(n)), *seed) for n in cfg.samples_sweep})
    return rows


def plan(cfg: BenchConfig, scenes: tuple[str, ...], with_lmscnet: dict[str, bool]) -> list[Job]:
    """Every evaluation job of the chosen scenes (and of the real sequence and the truth check if their scene is
    chosen)."""
    jobs = []
    for scene in (cfg.scene(n) for n in scenes):
        frames = () if scene.frames is None else ("--frames", str(scene.frames))
        groups = [(scene_entries(cfg, scene, with_lmscnet[scene.name]), frames),
                  (sweep_entries(cfg, scene), ("--frames", str(cfg.sweep_frames)))]
        for entries, limit in groups:
            for entry, args in entries.items():
                for seq in scene.sequences:
                    jobs.append(Job(f"{scene.name}/{_slug(entry)}/{seq}", scene.name, scene.name, entry,
                                    str(Path(scene.data) / "sequences" / seq), (*args, *limit)))
    jobs += _real_jobs(cfg, scenes, with_lmscnet) + _check_jobs(cfg, scenes, with_lmscnet)
    return jobs


REAL_ROWS = ("olsd {default}", "olsd {default}, no refine head", "scan alone", "lmscnet",
             "oracle labels: olsd {default}+labels", "oracle labels: scan+labels")
CHECK_ROWS = ("olsd {default}", "scan alone", "lmscnet")


def _real_jobs(cfg: BenchConfig, scenes: tuple[str, ...], with_lmscnet: dict[str, bool]) -> list[Job]:
    """The real sequence's rows, one group per accumulation window K (the first one: "real")."""
    real = cfg.real
    if real is None or real.scene not in scenes:
        return []
    scene = cfg.scene(real.scene)
    rows = scene_entries(cfg, scene, with_lmscnet[scene.name])
    jobs = []
    for i, k in enumerate(real.accumulate):
        group, prefix = ("real", "real") if i == 0 else (f"real, accumulate {k}", f"real_k{k}")
        for entry in (r.format(default=cfg.default) for r in REAL_ROWS):
            if entry in rows:
                jobs.append(Job(f"{prefix}/{_slug(entry)}", group, scene.name, entry, real.sequence,
                                (*rows[entry], "--accumulate", str(k))))
    return jobs


def _check_jobs(cfg: BenchConfig, scenes: tuple[str, ...], with_lmscnet: dict[str, bool]) -> list[Job]:
    """The truth check: its synthetic sequences scored against their voxel truth and each accumulated truth."""
    check = cfg.truth_check
    if check is None or check.scene not in scenes:
        return []
    rows = scene_entries(cfg, cfg.scene(check.scene), with_lmscnet[check.scene])
    limit = () if check.frames is None else ("--frames", str(check.frames))
    truths = [("truth check: voxel truth", "check_voxel", ())]
    truths += [(f"truth check: accumulate {k}", f"check_k{k}", ("--accumulate", str(k), *limit))
               for k in check.accumulate]
    jobs = []
    for group, prefix, extra in truths:
        for entry in (r.format(default=cfg.default) for r in CHECK_ROWS):
            if entry in rows:
                for seq in check.sequences:
                    jobs.append(Job(f"{prefix}/{_slug(entry)}/{seq}", group, check.scene, entry,
                                    str(Path(check.data) / "sequences" / seq), (*rows[entry], *extra)))
    return jobs


def _slug(entry: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in entry).strip("_")


def job_dir(out: Path, job: Job) -> Path:
    return out / "jobs" / job.key


def is_done(out: Path, job: Job) -> bool:
    """Whether the job ran to its end with these exact arguments (its job.json says so)."""
    meta = job_dir(out, job) / "job.json"
    if not meta.is_file():
        return False
    return json.loads(meta.read_text()).get("args") == list(job.args)


def warm_page_cache(inputs: list[str]) -> int:
    """Read every file of these inputs (sequence dirs or bags) once, so that the first job reads its frames from
    the OS page cache as every later job over them does; returns the bytes read."""
    total = 0
    for path in dict.fromkeys(inputs):
        root = Path(path)
        for f in sorted(root.rglob("*")) if root.is_dir() else [root]:
            if f.is_file():
                with open(f, "rb") as fh:
                    while chunk := fh.read(1 << 24):
                        total += len(chunk)
    return total


def run_job(out: Path, job: Job, threads: int, png_every: int) -> dict[str, Any]:
    """Run one `olsd eval` child (resuming its own partial report); return and write its job.json record.

    The child's output goes to OUT/jobs/<key>/eval.log. On Ctrl-C the child (same process group) saves its
    report and exits; the KeyboardInterrupt is re-raised once it has, and no job.json is written."""
    d = job_dir(out, job)
    d.mkdir(parents=True, exist_ok=True)
    resume = ("--resume",) if (d / "report.json").exists() else ()
    argv = [*job.argv(d), "--quiet", "--png-every", str(png_every), *resume]
    env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
    t0 = time.perf_counter()
    with open(d / "eval.log", "w") as log:
        proc = subprocess.Popen(argv, env=env, stdout=log, stderr=subprocess.STDOUT)
        try:
            status, usage = _wait(proc.pid)
            proc.returncode = os.waitstatus_to_exitcode(status)
        except KeyboardInterrupt:
            _wait(proc.pid)
            raise
    record = {"key": job.key, "args": list(job.args), "rc": proc.returncode,
              "wall_s": round(time.perf_counter() - t0, 3), "max_rss_mib": round(usage.ru_maxrss / 1024, 1),
              "log_tail": (d / "eval.log").read_text()[-1500:]}
    with atomic_path(d / "job.json") as tmp:
        tmp.write_text(json.dumps(record, indent=1))
    return record


def _wait(pid: int) -> tuple[int, Any]:
    """(wait status, rusage) of child `pid` alone (ru_maxrss in KiB on Linux)."""
    while True:
        try:
            _, status, usage = os.wait4(pid, 0)
            return status, usage
        except InterruptedError:
            continue
