import numpy as np
import pytest

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.sequence import SequenceReader
from olsd_ros.errors import DataFormatError

SHAPE = (256, 256, 32)


def test_real_scan_and_labels(kitti_seq):
    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    assert scan.shape[1] == 4 and 100_000 < len(scan) < 140_000
    labels = sk.read_point_labels(kitti_seq / "labels" / "000000.label", len(scan))
    semantic = labels & 0xFFFF
    assert {40, 50, 70} <= set(np.unique(semantic).tolist())  # road, building, vegetation
    with pytest.raises(DataFormatError, match="labels for a scan"):
        sk.read_point_labels(kitti_seq / "labels" / "000000.label", len(scan) - 1)


def test_round_trips_are_exact(tmp_path, kitti_seq):
    scan = sk.read_scan(kitti_seq / "velodyne" / "000002.bin")
    sk.write_scan(tmp_path / "s.bin", scan)
    assert (tmp_path / "s.bin").read_bytes() == (kitti_seq / "velodyne" / "000002.bin").read_bytes()
    labels = sk.read_point_labels(kitti_seq / "labels" / "000002.label")
    sk.write_point_labels(tmp_path / "l.label", labels & 0xFFFF, labels >> 16)
    assert (tmp_path / "l.label").read_bytes() == (kitti_seq / "labels" / "000002.label").read_bytes()
    for suffix in ("bin", "invalid", "occluded"):
        src = kitti_seq / "voxels" / f"000000.{suffix}"
        grid = sk.read_voxel_bits(src, SHAPE)
        sk.write_voxel_bits(tmp_path / f"v.{suffix}", grid)
        assert (tmp_path / f"v.{suffix}").read_bytes() == src.read_bytes()
    rng = np.random.default_rng(0)
    vox = rng.integers(0, 260, SHAPE).astype(np.uint16)
    sk.write_voxel_labels(tmp_path / "v.label", vox)
    assert (sk.read_voxel_labels(tmp_path / "v.label", SHAPE) == vox).all()
    poses = sk.read_poses(kitti_seq / "poses.txt")
    sk.write_poses(tmp_path / "poses.txt", poses)
    np.testing.assert_array_equal(sk.read_poses(tmp_path / "poses.txt"), poses)
    calib = sk.read_calib(kitti_seq / "calib.txt")
    sk.write_calib(tmp_path / "calib.txt", calib)
    back = sk.read_calib(tmp_path / "calib.txt")
    assert set(back) == set(calib) and all(np.array_equal(back[k], calib[k]) for k in calib)
    times = sk.read_times(kitti_seq / "times.txt")
    sk.write_times(tmp_path / "times.txt", times)
    np.testing.assert_array_equal(sk.read_times(tmp_path / "times.txt"), times)


def test_bit_order_is_msb_first_x_outermost():
    grid = np.zeros(SHAPE, dtype=bool)
    grid[0, 0, 0] = True  # first bit of the first byte
    grid[0, 0, 15] = True  # last bit of the second byte: z is fastest
    data = sk.pack_bits(grid)
    assert data[0] == 0x80 and data[1] == 0x01 and sum(data) == 0x81


def test_bad_files_named(tmp_path):
    (tmp_path / "t.bin").write_bytes(b"\0" * 18)
    with pytest.raises(DataFormatError, match="t.bin"):
        sk.read_scan(tmp_path / "t.bin")
    (tmp_path / "v.bin").write_bytes(b"\0" * 100)
    with pytest.raises(DataFormatError, match="expected 262144"):
        sk.read_voxel_bits(tmp_path / "v.bin", SHAPE)
    with pytest.raises(DataFormatError, match="no such"):
        sk.read_scan(tmp_path / "missing.bin")
    (tmp_path / "poses.txt").write_text("1 0 0\n")
    with pytest.raises(DataFormatError, match="12 numbers"):
        sk.read_poses(tmp_path / "poses.txt")
    with pytest.raises(DataFormatError, match="velodyne"):
        SequenceReader(tmp_path)


def test_failed_write_leaves_nothing(tmp_path):
    with pytest.raises(DataFormatError):
        sk.write_scan(tmp_path / "bad.bin", np.zeros((3, 3)))
    assert list(tmp_path.iterdir()) == []


def test_sequence_reader_real(full_kitti_seq):
    seq = SequenceReader(full_kitti_seq)
    assert len(seq) == 10 and seq.voxel_frame_ids()[:2] == [0, 5]
    frames = list(seq)
    assert [f.index for f in frames] == list(range(10))
    assert frames[0].labels is not None and len(frames[0].labels) == len(frames[0].scan)
    assert set(frames[5].voxels) == {"bin", "invalid", "occluded"} and frames[1].voxels == {}
    np.testing.assert_allclose(frames[0].pose, np.eye(4), atol=1e-6)
    # the car drives forward (+x of the velodyne) about 0.8 m per frame at the start of seq 00
    dx = frames[9].pose[0, 3] - frames[0].pose[0, 3]
    assert 3.0 < dx < 12.0 and abs(frames[9].pose[1, 3]) < 1.0
    assert np.all(np.diff([f.time for f in frames]) > 0.09)
