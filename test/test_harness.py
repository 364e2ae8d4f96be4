"""`olsd eval`: the harness on a tiny synthetic sequence with tiny models (report, results bag, PNGs, scan
baseline, bag input matched to ground truth, interrupt + resume), and ground truth accumulated on the real
SemanticKITTI sample."""

from __future__ import annotations

import argparse
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rescoring import rescored

from olsd_ros.cli import eval as eval_cli
from olsd_ros.data.bags import read_clouds, write_kitti_bag
from olsd_ros.data.sequence import SequenceReader
from olsd_ros.errors import DataFormatError, OlsdError, OutputExistsError
from olsd_ros.eval.accumulate import accumulated_truth, windows
from olsd_ros.eval.harness import evaluate
from olsd_ros.eval.results import MAP_TOPIC, MARKERS_TOPIC, load_prediction
from olsd_ros.eval.settings import EvalSettings
from olsd_ros.eval.sources import EvalFrame, SourceOptions
from olsd_ros.grid.clean import usable
from olsd_ros.grid.voxelize import occupancy
from olsd_ros.spec import get_spec
from olsd_ros.synth.writer import SynthOptions, synthesize

KITTI = get_spec("kitti")
GT_FRAMES = [0, 2]
SUMMARY_KEYS = {"frames", "completed", "failed", "scored", "iou", "miou", "precision", "recall", "per_class_iou",
                "latency_ms", "stages_ms", "setting", "observed", "unobserved"}


@pytest.fixture(scope="module")
def models(tiny_models) -> Path:
    return tiny_models


@pytest.fixture(scope="module")
def seq(tmp_path_factory) -> Path:
    """4 synthetic KITTI-like frames with ground truth at frames 0 and 2."""
    return synthesize(tmp_path_factory.mktemp("synth"), 3, 1, SynthOptions("kitti", 4, 2), progress=False)[0]


def olsd_settings(seq: Path, models: Path, out: Path, **kw) -> EvalSettings:
    return EvalSettings(str(seq), str(out), "olsd", str(models), structure_steps=2, latent_steps=2, png_every=1,
                        **kw)


def bag_messages(bag: Path) -> dict[str, list[int]]:
    """Header stamps (ns) per topic of a bag, read with rosbags' AnyReader."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    out: dict[str, list[int]] = {}
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for conn, _, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            header = msg.header if conn.topic == MAP_TOPIC else msg.markers[0].header
            out.setdefault(conn.topic, []).append(header.stamp.sec * 10**9 + header.stamp.nanosec)
    return out


@pytest.fixture(scope="module")
def full_run(seq, models, tmp_path_factory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("full")
    return out, evaluate(olsd_settings(seq, models, out), progress=False)


def test_report_results_bag_and_pngs(full_run, seq):
    out, summary = full_run
    report = json.loads((out / "report.json").read_text())
    assert set(report["summary"]) == SUMMARY_KEYS and report["summary"] == summary
    scored = int(np.asarray(report["confusion"]).sum())  # observed + unobserved = every scored voxel
    assert summary["observed"]["voxels"] + summary["unobserved"]["voxels"] == scored
    assert 0 < summary["observed"]["voxels"] < scored
    assert [f["frame"] for f in report["frames"]] == GT_FRAMES
    assert summary["frames"] == summary["completed"] == summary["scored"] == 2 and summary["failed"] == 0
    per_frame, iou, miou = rescored(out, seq, GT_FRAMES)
    assert summary["iou"] == pytest.approx(iou, abs=1e-9) and summary["miou"] == pytest.approx(miou, abs=1e-9)
    assert 0.0 < iou < 1.0 and 0.0 < miou
    assert set(summary["per_class_iou"]) == set(KITTI.taxonomy.class_names[1:])
    assert {"voxelize", "structure", "graph", "latent", "decode", "total", "read", "score"} <= set(
        summary["stages_ms"])
    assert summary["latency_ms"]["median"] <= summary["latency_ms"]["p90"]
    for frame, expected in zip(report["frames"], per_frame, strict=True):
        assert frame["status"] == "completed" and frame["reason"] is None
        assert frame["iou"] == pytest.approx(expected, abs=1e-9)
    assert np.asarray(report["confusion"]).sum() > 0
    stamps = [f["stamp_ns"] for f in report["frames"]]
    assert bag_messages(out / "results") == {MAP_TOPIC: stamps, MARKERS_TOPIC: stamps}
    assert all((out / f"frame_{i:06d}.png").stat().st_size > 0 for i in GT_FRAMES)


def test_interrupted_then_resumed_run_matches_the_uninterrupted_one(full_run, seq, models, tmp_path):
    def stop(record: dict) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        evaluate(olsd_settings(seq, models, tmp_path), on_frame=stop, progress=False)
    partial = json.loads((tmp_path / "report.json").read_text())
    assert [f["frame"] for f in partial["frames"]] == [0]
    assert len(bag_messages(tmp_path / "results")[MAP_TOPIC]) == 1  # the bag holds the frames done so far
    with pytest.raises(OutputExistsError, match="--resume"):
        evaluate(olsd_settings(seq, models, tmp_path), progress=False)
    with pytest.raises(OlsdError, match="different setting.*structure_steps"):
        evaluate(dataclasses.replace(olsd_settings(seq, models, tmp_path, resume=True), structure_steps=3),
                 progress=False)
    resumed = evaluate(olsd_settings(seq, models, tmp_path, resume=True), progress=False)
    report = json.loads((tmp_path / "report.json").read_text())
    assert [f["frame"] for f in report["frames"]] == GT_FRAMES  # each frame exactly once
    scores = ("frames", "completed", "failed", "scored", "iou", "miou", "precision", "recall", "per_class_iou")
    assert {k: resumed[k] for k in scores} == {k: full_run[1][k] for k in scores}
    assert report["confusion"] == json.loads((full_run[0] / "report.json").read_text())["confusion"]
    assert len(bag_messages(tmp_path / "results")[MAP_TOPIC]) == 2


def run_cli(argv: list[str]) -> int:
    parser = argparse.ArgumentParser()
    eval_cli.add_parser(parser.add_subparsers())
    args = parser.parse_args(["eval", *argv])
    return args.func(args)


def test_scan_baseline_with_and_without_labels(seq, kitti_seq, tmp_path, capsys):
    assert run_cli([str(seq), "--method", "scan", "--out", str(tmp_path / "occ"), "--quiet"]) == 0
    table = capsys.readouterr().out
    assert "IoU (completion) %" in table and "no semantics: IoU only" in table
    occ = json.loads((tmp_path / "occ" / "report.json").read_text())["summary"]
    assert occ["miou"] is None and occ["per_class_iou"] is None
    assert occ["iou"] == pytest.approx(rescored(tmp_path / "occ", seq, GT_FRAMES, semantic=False)[1], abs=1e-9)
    assert occ["precision"] > 0.95  # every hit voxel of the scan is occupied in the truth: frames line up
    assert run_cli([str(seq), "--method", "scan", "--use-labels", "--out", str(tmp_path / "sem"), "--quiet"]) == 0
    sem = json.loads((tmp_path / "sem" / "report.json").read_text())["summary"]
    assert sem["miou"] == pytest.approx(rescored(tmp_path / "sem", seq, GT_FRAMES)[2], abs=1e-9) and sem["miou"] > 0
    assert sem["frames"] == 2 and sem["setting"]["model"] is None
    assert "IoU building %" in capsys.readouterr().out
    with pytest.raises(OlsdError, match="--method lmscnet needs --model DIR"):
        run_cli([str(seq), "--method", "lmscnet", "--out", str(tmp_path / "lms")])
    with pytest.raises(DataFormatError, match="no voxels/.*label ground truth; pass --accumulate K"):
        run_cli([str(kitti_seq), "--method", "scan", "--out", str(tmp_path / "real")])


def test_report_pools_runs_by_summing_their_confusions(seq, tmp_path, capsys):
    from olsd_ros.cli.main import main
    from olsd_ros.eval.report import pooled

    assert run_cli([str(seq), "--method", "scan", "--out", str(tmp_path / "a"), "--quiet", "--frames", "1"]) == 0
    assert run_cli([str(seq), "--method", "scan", "--out", str(tmp_path / "b"), "--quiet"]) == 0
    reports = [json.loads((tmp_path / r / "report.json").read_text()) for r in "ab"]
    merged = pooled([tmp_path / r / "report.json" for r in "ab"], KITTI.taxonomy.class_names)
    assert (merged.confusion.matrix == np.add(*(np.asarray(r["confusion"]) for r in reports))).all()
    assert merged.summary()["scored"] == 3 and merged.summary()["iou"] != reports[1]["summary"]["iou"]
    capsys.readouterr()
    assert main(["report", str(tmp_path / "a"), str(tmp_path / "b"), "--json", str(tmp_path / "p.json")]) == 0
    assert "3 scored" in capsys.readouterr().out
    assert json.loads((tmp_path / "p.json").read_text())["iou"] == pytest.approx(merged.summary()["iou"])
    assert run_cli([str(seq), "--method", "scan", "--use-labels", "--out", str(tmp_path / "c"), "--quiet"]) == 0
    assert main(["report", str(tmp_path / "a"), str(tmp_path / "c")]) == 2  # another setting: refused, named
    err = capsys.readouterr().err
    assert "another setting" in err and "use_labels" in err
    assert main(["report", str(tmp_path / "a"), str(tmp_path / "missing")]) == 2


def test_report_into_a_closed_pipe_stops_quietly(seq, tmp_path):
    """`olsd report RUN | head`: the reader goes away; the CLI exits 141 (SIGPIPE's code) without a traceback."""
    assert run_cli([str(seq), "--method", "scan", "--out", str(tmp_path / "a"), "--quiet"]) == 0
    proc = subprocess.Popen([sys.executable, "-m", "olsd_ros.cli.main", "report", str(tmp_path / "a")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # before the child has imported anything, so its first print meets a closed pipe
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141, err
    assert "Traceback" not in err and "BrokenPipeError" not in err


def test_bag_input_matched_to_ground_truth_by_index(seq, tmp_path):
    bag = write_kitti_bag(seq, tmp_path / "bag", progress=False)
    from_bag = evaluate(EvalSettings(str(bag), str(tmp_path / "b"), "scan", png_every=0,
                                     source=SourceOptions(ground_truth=str(seq))), progress=False)
    from_seq = evaluate(EvalSettings(str(seq), str(tmp_path / "s"), "scan", png_every=0), progress=False)
    assert from_bag["iou"] == from_seq["iou"] and from_bag["scored"] == 2
    report = json.loads((tmp_path / "b" / "report.json").read_text())
    stamps = [c.stamp_ns for c in read_clouds(bag)]
    assert [(f["frame"], f["stamp_ns"]) for f in report["frames"]] == [(i, stamps[i]) for i in GT_FRAMES]
    unscored = evaluate(EvalSettings(str(bag), str(tmp_path / "u"), "scan", png_every=0, frames=3), progress=False)
    assert unscored["frames"] == 3 and unscored["scored"] == 0 and unscored["iou"] is None


def test_min_range_drops_the_near_points_for_every_method(seq, tmp_path):
    """--min-range: the scan baseline's prediction is the voxelized scan without its points near the sensor."""
    xyz = SequenceReader(seq, KITTI.grid).frame(GT_FRAMES[0]).scan[:, :3]
    near = np.linalg.norm(xyz, axis=1) <= 8.0
    assert near.any() and not near.all()
    run = evaluate(EvalSettings(str(seq), str(tmp_path / "m"), "scan", png_every=0, min_range=8.0), progress=False)
    assert run["setting"]["min_range"] == 8.0
    got = load_prediction(tmp_path / "m", GT_FRAMES[0]) > 0
    np.testing.assert_array_equal(got, occupancy(xyz[usable(xyz, 80.0, 8.0)], KITTI))
    assert not np.array_equal(got, occupancy(xyz, KITTI))


def test_windows_clip_at_the_ends():
    got = [(c, w) for c, w in windows(range(5), 1)]
    assert got == [(0, [0, 1]), (1, [0, 1, 2]), (2, [1, 2, 3]), (3, [2, 3, 4]), (4, [3, 4])]
    assert [w for _, w in windows(range(2), 3)] == [[0, 1], [0, 1]]


def test_accumulated_truth_on_the_real_sample_holds_the_scan(full_kitti_seq):
    reader = SequenceReader(full_kitti_seq)
    frames = [reader.frame(i) for i in range(2, 7)]  # frame 4 and K = 2 either side
    scans = [EvalFrame(f.index, 0, "velodyne", f.scan[:, :3], f.labels, f.pose) for f in frames]
    labels = [KITTI.taxonomy.to_learning(f.labels) for f in frames]
    target, invalid = accumulated_truth(scans[2], scans, labels, KITTI)
    own = occupancy(scans[2].xyz, KITTI)
    assert (target[own] > 0).mean() >= 0.95
    assert (target > 0).sum() > 1.2 * own.sum()  # the neighbours add what this scan did not see
    assert not invalid[target > 0].any() and 0.0 < invalid.mean() < 1.0
    assert set(np.unique(target).tolist()) - {0, 255} <= set(range(1, KITTI.num_classes))


def test_structure_truth_confines_predictions_to_the_truth_cells(seq, models, tmp_path):
    """--structure truth: olsd skips stage 1 and the scan baseline is masked, both to the GT coarse cells."""
    from olsd_ros.data import semantickitti as sk
    from olsd_ros.grid.voxelize import coarse_occupancy

    truth = sk.read_voxel_labels(seq / "voxels" / "000000.label", KITTI.grid)
    cells = coarse_occupancy((truth != 0) & (truth != 255), KITTI)
    outside = ~np.repeat(np.repeat(np.repeat(cells, 8, 0), 8, 1), 2, 2)
    for method, extra in (("olsd", {"model": str(models), "structure_steps": 2, "latent_steps": 2}), ("scan", {})):
        out = tmp_path / method
        summary = evaluate(EvalSettings(str(seq), str(out), method, png_every=0, use_labels=True,
                                        structure="truth", **extra), progress=False)
        assert summary["completed"] == 2 and summary["setting"]["structure"] == "truth"
        grid = load_prediction(out, 0)
        assert grid.any() and not grid[outside].any()
        if method == "olsd":
            assert "structure" not in summary["stages_ms"]  # stage 1 replaced by the given structure


def test_olsd_carving_scores_each_margin_against_truth(seq, capsys):
    """`olsd carving`: per margin, the truth's occupied and free voxels carved; the grazing margin carves a subset
    of the voxel margin's voxels, so neither share can be larger; counts by hand on a tiny grid."""
    from olsd_ros.cli.main import main
    from olsd_ros.eval.carving_check import CarvingCounts

    assert main(["carving", str(seq)]) == 0
    rows = [line.split("|")[1:-1] for line in capsys.readouterr().out.splitlines() if line.startswith("| all")]
    shares = {r[1].strip(): (float(r[2].strip(" %")), float(r[3].strip(" %"))) for r in rows}
    assert set(shares) == {"voxel", "grazing"}
    assert shares["grazing"][0] <= shares["voxel"][0] and 0 < shares["grazing"][1] <= shares["voxel"][1]
    counts = CarvingCounts()
    target = np.array([0, 0, 3, 3, 255], np.uint8).reshape(5, 1, 1)
    carved = np.array([1, 0, 1, 1, 1], bool).reshape(5, 1, 1)
    counts.add(carved, target, np.array([0, 0, 0, 1, 0], bool).reshape(5, 1, 1))
    assert (counts.occupied, counts.occupied_carved, counts.free, counts.free_carved) == (2, 1, 2, 1)
    assert counts.false_free == 0.5 and counts.free_proved == 0.5


def test_olsd_carving_exact_compares_the_online_carving_with_the_ray_traversal(seq, capsys):
    """`olsd carving --exact`: on every scan the hits agree exactly, most voxels share a state, nearly every voxel
    the online carving frees is free for the traversal too; both margins, both times; counts by hand."""
    from olsd_ros.cli.main import main
    from olsd_ros.eval.carving_check import TraversalAgreement

    assert main(["carving", str(seq), "--exact", "--max-frames", "2"]) == 0
    rows = [line.split("|")[1:-1] for line in capsys.readouterr().out.splitlines() if line.startswith(f"| {seq}")]
    assert {r[1].strip() for r in rows} == {"voxel", "grazing"}
    for r in rows:
        assert int(r[2]) == 2 and int(r[4]) == 0
        assert float(r[3].strip(" %")) >= 90 and float(r[5].strip(" %")) >= 85 and 0 < float(r[6].strip(" %")) <= 100
        assert float(r[7]) > 0 and float(r[8]) > 0
    a = TraversalAgreement()
    a.add(np.array([0, 1, 1, 2, 2], np.uint8), np.array([0, 1, 0, 2, 1], np.uint8))
    assert (a.voxels, a.same, a.hits_differ, a.online_free, a.exact_free, a.both_free) == (5, 3, 1, 2, 2, 1)
    assert a.agreement == 0.6 and a.free_precision == 0.5 and a.free_recall == 0.5
    a += a
    assert a.voxels == 10 and a.free_precision == 0.5
