"""`olsd sim-vs-real`: rings recovered from elevations, per-scan statistics with known values, the CLI writes
its figures."""

from __future__ import annotations

import json

import numpy as np
import pytest

from olsd_ros.bench.sim_real import ring_of, side_stats
from olsd_ros.cli.main import main
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.sequence import write_sequence_meta
from olsd_ros.synth.lidar import hdl64e


def test_rings_are_recovered_from_the_beam_elevations():
    lidar = hdl64e(columns=90)
    dirs = lidar.directions() * np.random.default_rng(0).uniform(3, 60, (64 * 90, 1))
    np.testing.assert_array_equal(ring_of(dirs, lidar), np.repeat(np.arange(64), 90))


def test_statistics_of_a_known_scan(tmp_path):
    lidar = hdl64e(columns=90)
    seq = tmp_path / "sequences" / "00"
    xyz = lidar.directions()[: 90 * 10] * 11.0  # the top 10 rings, all at 11 m
    labels = np.full(len(xyz), 40, np.uint32)  # road
    labels[:90] = 50  # building on ring 0
    sk.write_scan(seq / "velodyne" / "000000.bin", np.c_[xyz, np.full(len(xyz), 0.25)].astype(np.float32))
    (seq / "labels").mkdir()
    labels.tofile(seq / "labels" / "000000.label")
    write_sequence_meta(seq, np.eye(4)[None], np.zeros(1), np.eye(4))
    s = side_stats("t", [seq], lidar, 5)
    assert s.scans == 1 and s.points.tolist() == [900] and s.returned[0] == 900 / (64 * 90)
    assert s.per_ring[0, :10].tolist() == [90] * 10 and s.per_ring[0, 10:].sum() == 0
    assert s.ranges[5] == 1.0 and s.median_range == pytest.approx(11.0)  # the 10..12 m bin
    assert s.ground[0] == 0.9 and s.intensity[2] == 1.0
    assert main(["sim-vs-real", "--real", str(seq), "--synthetic", str(seq), "--out", str(tmp_path / "o")]) == 0
    result = json.loads((tmp_path / "o" / "sim_vs_real.json").read_text())
    assert result["real"] == result["synthetic"] and result["real"]["top_classes"] == {"road": 0.9, "building": 0.1}
    assert (tmp_path / "o" / "sim_vs_real.png").is_file() and (tmp_path / "o" / "bev.png").is_file()
