"""`olsd sim-vs-real`: rings recovered from the scan order and from elevations, missing rays from azimuth gaps,
per-scan statistics with known values, the CLI's groups and figures, the measured HDL-64E table."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from olsd_ros.bench.sim_real import (
    azimuth,
    beam_table_source,
    class_distance,
    measure_hdl64e,
    ring_gaps,
    ring_of,
    rings_by_order,
    side_stats,
)
from olsd_ros.cli.main import main
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.sequence import write_sequence_meta
from olsd_ros.synth import lidar as lidar_mod
from olsd_ros.synth.lidar import hdl64e, hdl64e_kitti


def _points(az_deg: np.ndarray, elev_deg: float, rng: np.random.Generator) -> np.ndarray:
    az, el = np.radians(az_deg), np.radians(elev_deg)
    r = rng.uniform(3.0, 40.0, len(az_deg))[:, None]
    return r * np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.full(len(az), np.sin(el))], axis=1)


def test_rings_are_recovered_from_the_scan_order():
    rng = np.random.default_rng(0)
    step = 0.2
    turn = np.arange(0.0, 360.0, step)
    rings = [
        turn[turn >= 100.0],  # the first ring starts mid-turn
        turn[(turn < 40.0) | (turn > 75.0)],  # a gap (sky)
        np.r_[turn[:-1], 0.05, 359.9],  # azimuth jitter across the forward cut: a spurious two-point wrap
        np.r_[turn[:900], 180.1, 179.95, turn[902:]],  # two points swapped behind the sensor: no wrap there
        turn[::3],
    ]
    xyz = np.concatenate([_points(a, 2.0 - 3.0 * k, rng) for k, a in enumerate(rings)])
    expected = np.repeat(np.arange(5), [len(a) for a in rings])
    np.testing.assert_array_equal(rings_by_order(xyz, 5), expected)
    assert rings_by_order(xyz, 6) is None  # the order gives 5 rings, not 6
    assert rings_by_order(xyz[expected != 3], 5) is None  # a ring without points: the count is off


def test_the_simulators_sweeps_come_back_ring_by_ring():
    for lidar in (hdl64e(columns=90), hdl64e_kitti(columns=90)):
        dirs = (lidar.directions() * 10.0).astype(np.float32)  # float32 like a written scan: az 0 may round below
        np.testing.assert_array_equal(rings_by_order(dirs, 64), np.repeat(np.arange(64), 90))


def test_rings_are_recovered_from_the_beam_elevations():
    lidar = hdl64e(columns=90)
    dirs = lidar.directions() * np.random.default_rng(0).uniform(3, 60, (64 * 90, 1))
    np.testing.assert_array_equal(ring_of(dirs, lidar), np.repeat(np.arange(64), 90))


def test_missing_rays_are_counted_from_the_azimuth_gaps():
    az = np.radians(np.r_[np.arange(0, 100), np.arange(110, 200)] * 1.8)  # ring 0: 10 of 200 rays missing
    az = np.r_[az, np.radians(np.arange(0, 360, 2.0))]  # ring 1: complete
    ring = np.repeat([0, 1], [190, 180])
    coverage, order, missing = ring_gaps(az, ring, 3)
    np.testing.assert_allclose(coverage, [0.95, 1.0, 0.0])
    assert missing.sum() == pytest.approx(10.0) and missing[order == 99].item() == pytest.approx(10.0)
    np.testing.assert_allclose(azimuth(np.array([[1.0, -1e-9, 0.0], [0.0, -1.0, 0.0]])), [0.0, 1.5 * np.pi])


def _write(seq: Path, xyz: np.ndarray, labels: np.ndarray) -> None:
    sk.write_scan(seq / "velodyne" / "000000.bin", np.c_[xyz, np.full(len(xyz), 0.25)].astype(np.float32))
    (seq / "labels").mkdir()
    labels.astype(np.uint32).tofile(seq / "labels" / "000000.label")
    write_sequence_meta(seq, np.eye(4)[None], np.zeros(1), np.eye(4))


def test_statistics_of_a_known_scan(tmp_path):
    lidar = hdl64e(columns=90)
    seq = tmp_path / "sequences" / "00"
    xyz = lidar.directions()[: 90 * 10] * 11.0  # the top 10 rings, all at 11 m
    labels = np.full(len(xyz), 40, np.uint32)  # road
    labels[:90] = 50  # building on ring 0
    _write(seq, xyz, labels)
    s = side_stats("t", [seq], lidar, 5)
    assert s.scans == 1 and s.points.tolist() == [900] and s.returned[0] == 900 / (64 * 90)
    assert s.by_order == 0  # 10 rings in the order, not 64: rings from the elevations
    assert s.per_ring[0, :10].tolist() == [90] * 10 and s.per_ring[0, 10:].sum() == 0
    np.testing.assert_allclose(s.coverage[0], [1.0] * 10 + [0.0] * 54)
    assert s.empty_bins[:10].sum() == 10 * (360 - 90) and (s.empty_bins[10:] == 1).all()
    assert s.ranges[5] == 1.0 and s.median_range == pytest.approx(11.0)  # the 10..12 m bin
    assert s.ground[0] == 0.9 and s.intensity[2] == 1.0 and s.beside.sum() == 0
    assert main(["sim-vs-real", "--real", str(seq), "--synthetic", str(seq), "--out", str(tmp_path / "o")]) == 0
    result = json.loads((tmp_path / "o" / "sim_vs_real.json").read_text())
    assert set(result) == {"sensor", "real", "synthetic"}
    assert result["real"] == result["synthetic"] and result["real"]["top_classes"] == {"road": 0.9, "building": 0.1}
    assert class_distance(result["real"]["class_shares"], {"road": 0.5, "car": 0.5}) == pytest.approx(0.5)
    for name in ("sim_vs_real.png", "missing.png", "bev.png"):
        assert (tmp_path / "o" / name).is_file()


def test_two_labeled_synthetic_groups_and_misses_beside_a_class(tmp_path, capsys):
    lidar = hdl64e_kitti(columns=100)
    full = lidar.directions() * 8.0
    labels = np.full(len(full), 40)  # road everywhere ...
    labels[np.arange(len(full)) % 100 < 20] = 10  # ... but cars at columns 0..19 of every ring
    seqs = {}
    for name, drop in (("full", []), ("holed", np.arange(64)[:, None] * 100 + np.array([5, 50]))):
        keep = np.ones(len(full), bool)
        keep[np.ravel(drop).astype(int)] = False  # one ray missing among the cars, one on the road, each ring
        seqs[name] = tmp_path / name / "sequences" / "00"
        _write(seqs[name], full[keep], labels[keep])
    out = tmp_path / "o"
    argv = ["sim-vs-real", "--real", str(seqs["full"]), "--synthetic", str(seqs["full"]), "--synthetic",
            str(seqs["holed"]), "--label", "old", "--label", "new", "--out", str(out)]
    assert main(argv) == 0
    table = capsys.readouterr().out
    assert "| | real | old | new |" in table
    assert "| class shares, total variation from real | 0.00 | 0.00 | 0.01 |" in table  # car 0.2 against 19/98
    result = json.loads((out / "sim_vs_real.json").read_text())
    assert set(result) == {"sensor", "real", "old", "new"} and result["real"] == result["old"]
    assert result["real"]["rings_from_order"] == 1 and result["real"]["turn_returned"] == pytest.approx(1.0)
    new = result["new"]
    assert new["turn_returned"] == pytest.approx(0.98) and new["points_per_ring_cv"] == pytest.approx(0.0)
    assert new["missing_beside"]["car"] == pytest.approx(1 / 20)  # 1 of the 20 car rays lost
    assert new["missing_beside"]["road"] == pytest.approx(1 / 80)
    assert main(argv[:-6] + ["--label", "only", "--out", str(out)]) == 2  # two groups, one label
    assert main(["sim-vs-real", "--real", str(seqs["full"])]) == 2  # neither --synthetic nor --beam-table


def test_real_scans_come_back_in_64_rings(kitti_seq):
    for f in range(3):
        xyz = sk.read_scan(kitti_seq / "velodyne" / f"{f:06d}.bin")[:, :3]
        ring = rings_by_order(xyz, 64)
        assert ring is not None and (np.diff(ring) >= 0).all() and (np.bincount(ring) > 1000).all()
        elev = np.degrees(np.arctan2(xyz[:, 2], np.hypot(xyz[:, 0], xyz[:, 1])))
        medians = np.array([np.median(elev[ring == k]) for k in range(64)])
        assert (np.diff(medians) < 0).all()  # ring by ring from the top beam down
        np.testing.assert_allclose(medians, hdl64e_kitti().elevations, atol=0.12)  # one scan vs ten


def test_the_stored_hdl64e_table_is_what_the_real_sample_gives(full_kitti_seq, capsys):
    table = measure_hdl64e([full_kitti_seq])
    assert table.scans == 10 and len(table.elevations) == 64
    np.testing.assert_allclose(table.elevations, lidar_mod.KITTI_HDL64E_ELEVATIONS, atol=5e-4)
    np.testing.assert_allclose(table.turn_returned, lidar_mod.KITTI_HDL64E_TURN_RETURNED, atol=5e-4)
    assert table.body == lidar_mod.KITTI_EGO_BODY and table.shadow == lidar_mod.KITTI_RACK_SHADOW
    assert np.abs(table.residual).max() < 0.04  # body and shadow explain the lower beams' losses
    assert main(["sim-vs-real", "--real", str(full_kitti_seq), "--beam-table"]) == 0
    assert capsys.readouterr().out.strip() == beam_table_source(table)
