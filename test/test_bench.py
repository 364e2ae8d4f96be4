"""`olsd bench` on a tiny synthetic sequence with tiny models: rows merged from the eval jobs, Markdown and
JSON written, picture grid, resume without rerunning finished jobs, refusal to mix runs, clear path errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch
import yaml
from rescoring import rescored

from olsd_ros.bench import jobs as J
from olsd_ros.bench.config import BenchConfigError, load_bench_config
from olsd_ros.bench.report import merged_row
from olsd_ros.bench.run import benchmark
from olsd_ros.cli.main import main
from olsd_ros.errors import OutputExistsError
from olsd_ros.synth.writer import SynthOptions, synthesize

pytestmark = pytest.mark.slow  # training and benchmarking: `make test-all`


@pytest.fixture(scope="module")
def setup(tmp_path_factory, tiny_models) -> tuple[Path, Path]:
    """(bench config path, a folder) over one 3-frame synthetic kitti sequence with GT at frames 0 and 2."""
    torch.set_num_threads(1)
    tmp = tmp_path_factory.mktemp("bench")
    models = tiny_models
    synthesize(tmp / "data", 7, 1, SynthOptions("kitti", 3, 2), progress=False)
    cfg = {"seed": 0, "threads": 1, "default": "fast", "quality": "slow",
           "settings": {"fast": {"structure_steps": 1, "latent_steps": 1},
                        "slow": {"structure_steps": 2, "latent_steps": 2}},
           "steps_sweep": [1, 3], "samples_sweep": [2], "sweep_frames": 1,
           "scenes": {"kitti": {"models": str(models), "data": str(tmp / "data"), "sequences": ["00"],
                                "generation": {"samples": 2, "steps": [[2, 1], [0, 0]],
                                               "floor_root": str(tmp / "data"), "floor_sequences": ["00"],
                                               "floor_count": 2}}}}
    path = tmp / "bench.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path, tmp


@pytest.fixture(scope="module")
def first_run(setup) -> tuple[Path, dict]:
    path, tmp = setup
    out = tmp / "out"
    return out, benchmark(load_bench_config(path), str(path), out, ("kitti",), extras=False, progress=False)


def test_rows_tables_and_pictures(first_run):
    out, bench = first_run
    rows = bench["rows"]["kitti"]
    assert list(rows) == ["olsd fast", "olsd fast, blend", "olsd fast, both", "olsd fast, guidance 2",
                          "olsd fast, both, min-seen 0.5", "olsd fast, no front end", "olsd fast, no refine head",
                          "olsd slow",
                          "olsd fast, hits only", "scan alone", "oracle structure: olsd fast",
                          "oracle labels: olsd fast+labels",
                          "oracle labels: scan+labels", "oracle structure: olsd fast+labels",
                          "oracle structure: scan+labels", "steps 1", "steps 3", "samples 2"]
    assert any("lmscnet baseline is skipped" in n for n in bench["notes"])  # no lmscnet/ in the tiny models
    for name, r in rows.items():
        assert r["exit_codes"] == [0] and not r["missing_jobs"], name
        assert r["peak_rss_mib"] > 50  # a python + numpy child at least
        assert r["frames"] == (1 if name.startswith(("steps", "samples")) else 2) and r["failed"] == 0
        assert (r["miou"] is None) == (name == "scan alone")
        job = out / "jobs" / "kitti" / J._slug(name) / "00"
        frames = [f["frame"] for f in json.loads((job / "report.json").read_text())["frames"]]
        _, iou, miou = rescored(job, out.parent / "data" / "sequences" / "00", frames, r["miou"] is not None)
        assert r["iou"] == pytest.approx(iou, abs=1e-9) and 0.0 < iou < 1.0, name
        assert r["miou"] is None or r["miou"] == pytest.approx(miou, abs=1e-9), name
    assert rows["oracle labels: scan+labels"]["precision"] == pytest.approx(1.0)  # the scan's voxels are in its GT
    assert rows["scan alone"]["iou"] == pytest.approx(rows["oracle labels: scan+labels"]["iou"])  # same voxels
    # what the scan saw: olsd keeps every hit, so it recalls all of the scan's own voxels and more
    assert rows["olsd fast"]["recall"] >= rows["scan alone"]["recall"]
    assert rows["scan alone"]["observed"]["iou"] > rows["scan alone"]["unobserved"]["iou"]
    assert "structure" in rows["oracle labels: olsd fast+labels"]["stages_ms"]
    assert "refine" in rows["olsd fast"]["stages_ms"] and "refine" not in rows["olsd fast, no refine head"]["stages_ms"]
    sampled = json.loads((out / "jobs" / "kitti" / "samples_2" / "00" / "report.json").read_text())
    assert sampled["summary"]["setting"]["num_samples"] == 2
    assert "structure" not in rows["oracle structure: olsd fast+labels"]["stages_ms"]
    assert "structure" not in rows["oracle structure: olsd fast"]["stages_ms"]
    md = (out / "bench.md").read_text()
    assert "| olsd slow | 2 (0) |" in md and "Per-class IoU %" in md and "| kitti | latent |" in md
    assert "unobserved IoU / mIoU %" in md
    assert bench["model_sizes"]["kitti"]["vae"]["params"] > 0
    assert json.loads((out / "bench.json").read_text())["rows"] == bench["rows"]
    assert bench["pictures"]["kitti"] == str(out / "kitti_grid.png") and (out / "kitti_grid.png").stat().st_size


def test_resume_reruns_only_unfinished_jobs_and_refuses_mixing(setup, first_run):
    path, _ = setup
    out, bench = first_run
    cfg = load_bench_config(path)
    with pytest.raises(OutputExistsError, match="--resume"):
        benchmark(cfg, str(path), out, ("kitti",), extras=False, progress=False)
    jobs = J.plan(cfg, ("kitti",), {"kitti": False})
    interrupted = jobs[2]
    (J.job_dir(out, interrupted) / "job.json").unlink()  # as if stopped before its end
    stamps = {j.key: (J.job_dir(out, j) / "job.json").stat().st_mtime_ns for j in jobs if j != interrupted}
    again = benchmark(cfg, str(path), out, ("kitti",), resume=True, extras=False, progress=False)
    assert {j.key: (J.job_dir(out, j) / "job.json").stat().st_mtime_ns for j in jobs if j != interrupted} == stamps
    assert (J.job_dir(out, interrupted) / "job.json").is_file()
    assert again["rows"]["kitti"]["olsd fast"]["iou"] == bench["rows"]["kitti"]["olsd fast"]["iou"]


def test_missing_model_or_data_is_named(setup, tmp_path):
    path, tmp = setup
    raw = yaml.safe_load(path.read_text())
    raw["scenes"]["kitti"]["models"] = str(tmp / "nowhere")
    raw["scenes"]["kitti"]["sequences"] = ["00", "09"]
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(raw))
    cfg = load_bench_config(bad)
    with pytest.raises(BenchConfigError) as err:
        benchmark(cfg, str(bad), tmp_path / "o", ("kitti",), extras=False, progress=False)
    assert "nowhere/vae" in str(err.value) and "sequences/09" in str(err.value)
    assert not (tmp_path / "o").exists()  # nothing ran
    with pytest.raises(BenchConfigError, match="no such bench config"):
        load_bench_config(tmp_path / "absent.yaml")


def test_extras_measured_once_and_tabulated(setup, first_run):
    """Generation MMD / KID and sparse-vs-dense run in-process after the jobs, cached in OUT/extras."""
    path, _ = setup
    out, _ = first_run
    cfg = load_bench_config(path)
    bench = benchmark(cfg, str(path), out, ("kitti",), resume=True, progress=False)
    gen = bench["generation"]["kitti"]["olsd 2 + 1 steps"]
    assert gen["samples"] == 2 and gen["references"] == 2 and gen["mmd"] == gen["mmd"]  # finite, not NaN
    assert (gen["structure_steps"], gen["latent_steps"]) == (2, 1)
    default = bench["generation"]["kitti"]["olsd 10 + 10 steps (default)"]  # no defaults.yaml: the fallback
    assert (default["structure_steps"], default["latent_steps"]) == (10, 10)
    given = bench["generation"]["kitti"]["olsd stage 2 on the real floor's structures"]
    assert given["structure_steps"] is None and given["latent_steps"] == 10 and given["samples"] == 2
    assert bench["generation"]["kitti"]["real floor"]["samples"] == 2
    dense = bench["sparse_vs_dense"]["kitti"]
    assert dense["scenes"] == 2 and dense["dense"]["cells"][0] == 32 * 32 * 16
    assert dense["sparse"]["rows"]["5"]["mean"] < 32 * 32 * 16  # the graph holds fewer rows than dense cells
    cached = out / "extras" / "kitti_generation.json"
    stamp = cached.stat().st_mtime_ns
    benchmark(cfg, str(path), out, ("kitti",), resume=True, progress=False)
    assert cached.stat().st_mtime_ns == stamp
    md = (out / "bench.md").read_text()
    assert "## Generation: kitti" in md and "| olsd 2 + 1 steps | 2 + 1 |" in md and "dense (untrained)" in md
    assert "| olsd stage 2 on the real floor's structures | given + 10 |" in md


def test_extras_only_runs_no_evaluation(setup, tmp_path, capsys):
    path, _ = setup
    out = tmp_path / "extras"
    assert main(["bench", "--config", str(path), "--out", str(out), "--extras-only", "--no-progress"]) == 0
    bench = json.loads((out / "bench.json").read_text())
    assert bench["rows"] == {} and not (out / "jobs").exists()
    assert set(bench["generation"]["kitti"]) >= {"olsd 2 + 1 steps", "olsd 10 + 10 steps (default)"}
    assert "## Generation: kitti" in capsys.readouterr().out


def test_real_windows_and_truth_check(setup, tmp_path):
    """One group per accumulation window of the real sequence (the first is "real") and the truth check's groups;
    against an accumulated truth the scan alone is exact (its points are in the truth) and recalls more than
    against the voxel truth (the accumulated truth holds only what some scan hit)."""
    path, tmp = setup
    raw = yaml.safe_load(path.read_text())
    seq = str(tmp / "data" / "sequences" / "00")
    raw["real"] = {"scene": "kitti", "sequence": seq, "accumulate": [1, 0]}
    raw["truth_check"] = {"scene": "kitti", "data": str(tmp / "data"), "sequences": ["00"], "accumulate": [1],
                          "frames": 2}
    cfg_path = tmp_path / "bench.yaml"
    cfg_path.write_text(yaml.safe_dump(raw))
    cfg = load_bench_config(cfg_path)
    jobs = [j for j in J.plan(cfg, ("kitti",), {"kitti": False}) if j.scene != "kitti"]
    groups = {j.scene for j in jobs}
    assert groups == {"real", "real, accumulate 0", "truth check: voxel truth", "truth check: accumulate 1"}
    assert all(j.args[-2:] == ("--accumulate", "1") for j in jobs if j.scene == "real")
    scans = {j.scene: j for j in jobs if j.entry == "scan alone" and j.scene.startswith("truth check")}
    out = tmp_path / "out"
    for job in scans.values():
        assert J.run_job(out, job, 1, 0)["rc"] == 0
    voxel, acc = (merged_row(out, [scans[f"truth check: {g}"]]) for g in ("voxel truth", "accumulate 1"))
    assert acc["frames"] == 2 and acc["precision"] == pytest.approx(1.0)
    assert acc["recall"] > voxel["recall"] and acc["iou"] > voxel["iou"]
    raw["real"]["accumulate"] = [1, -1]
    cfg_path.write_text(yaml.safe_dump(raw))
    with pytest.raises(BenchConfigError, match="real.accumulate"):
        load_bench_config(cfg_path)


def test_page_cache_warmed_before_the_first_job(tmp_path, monkeypatch):
    """run_jobs reads every input once before timing any job; a finished job's input is not read again."""
    from olsd_ros.bench.run import run_jobs

    seq, bag = tmp_path / "seq", tmp_path / "scan.mcap"
    (seq / "velodyne").mkdir(parents=True)
    (seq / "velodyne" / "000000.bin").write_bytes(b"x" * 1000)
    (seq / "poses.txt").write_bytes(b"y" * 24)
    bag.write_bytes(b"z" * 7)
    assert J.warm_page_cache([str(seq), str(bag), str(seq)]) == 1031  # each input once

    events = []
    monkeypatch.setattr(J, "warm_page_cache", lambda inputs: events.append(("warm", list(inputs))))
    monkeypatch.setattr(J, "run_job", lambda out, job, threads, png_every: events.append(("run", job.key))
                        or {"rc": 0})
    jobs = [J.Job(f"g/e/{i}", "kitti", "kitti", "e", str(p), ()) for i, p in enumerate((seq, bag))]
    run_jobs(tmp_path / "out", jobs, 1, progress=False)
    assert events == [("warm", [str(seq), str(bag)]), ("run", "g/e/0"), ("run", "g/e/1")]
