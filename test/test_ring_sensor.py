"""The 32-ring driver message measured (olsd_ros.bench.ring_sensor): the preset's beam table is what the message
gives, a scan of that preset measures like it, and a file that is not such a message is refused by name."""

from __future__ import annotations

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from olsd_ros.bench import ring_sensor as rs
from olsd_ros.data import semantickitti as sk
from olsd_ros.errors import DataFormatError
from olsd_ros.synth.lidar import RING32_ELEVATIONS, ring32_measured
from olsd_ros.synth.writer import SynthOptions, synthesize


def test_measured_table_is_the_messages(real_cloud_path):
    xyz, ring = rs.read_cloud(real_cloud_path)
    assert 30_000 < len(xyz) < 64_000 - 4_000  # repeats of single echoes and the rays at the origin are gone
    assert len(np.unique(np.c_[ring, xyz], axis=0)) == len(xyz)
    lidar = ring32_measured()
    s = rs.measure("real", [(xyz, ring)], 32, lidar.columns)
    np.testing.assert_allclose(s.elevations, RING32_ELEVATIONS, atol=1e-3)
    assert s.lone < 0.01 and s.runs > 0.03  # its misses run together
    assert s.turn_returned[:8].mean() < s.turn_returned[-8:].mean()  # upper rings see open sky
    assert 0.3 < s.near < 0.6 and 0.3 < s.near_turn < 0.8  # the platform: close returns over part of the turn
    assert s.far_range_pct[2] > s.range_pct[2]


def test_near_field_counts_a_body_around_part_of_the_turn():
    az = np.radians(np.arange(0.0, 360.0, 1.0))
    ring = np.where(az < np.pi, 1.0, 10.0)  # half the turn at 1 m (a body), half at 10 m
    xyz = np.c_[ring * np.cos(az), ring * np.sin(az), np.zeros_like(az)]
    near, turn, far = rs.near_field(xyz)
    assert near == pytest.approx(0.5) and turn == pytest.approx(0.5, abs=0.03)
    np.testing.assert_allclose(far, 10.0)


def test_a_scan_of_the_preset_measures_like_its_table(tmp_path):
    lidar = ring32_measured()
    (seq,) = synthesize(tmp_path, 3, 1, SynthOptions("kitti", frames=1, gt_every=1, lidar=lidar), progress=False)
    scans = rs.synthetic_scans([seq], lidar, 1)
    s = rs.measure("synthetic", scans, 32, lidar.columns)
    hit = ~np.isnan(s.elevations)
    assert hit.sum() >= 28
    np.testing.assert_allclose(s.elevations[hit], np.asarray(RING32_ELEVATIONS)[hit], atol=0.05)
    assert s.lone < 0.025  # 0.32% dropout, plus rays through foliage and past edges (ring32's 4% gives > 4%)
    assert len(sk.read_scan(seq / "velodyne" / "000000.bin")) <= 32 * lidar.columns


def test_other_files_are_refused_by_name(tmp_path, real_cloud_path):
    junk = tmp_path / "junk.bin"
    junk.write_bytes(b"\x00\x01" * 10)
    with pytest.raises(DataFormatError, match="not a CDR-serialized"):
        rs.read_cloud(junk)
    with pytest.raises(DataFormatError, match="no such file"):
        rs.read_cloud(tmp_path / "absent.bin")
    store = get_typestore(Stores.ROS2_JAZZY)
    msg = store.deserialize_cdr(real_cloud_path.read_bytes(), "sensor_msgs/msg/PointCloud2")
    msg.fields = [f for f in msg.fields if f.name != "ring"]
    no_ring = tmp_path / "no_ring.bin"
    no_ring.write_bytes(bytes(store.serialize_cdr(msg, "sensor_msgs/msg/PointCloud2")))
    with pytest.raises(DataFormatError, match="no `ring` field"):
        rs.read_cloud(no_ring)
