import argparse
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from olsd_ros.cli import bag as bag_cli
from olsd_ros.data import bags
from olsd_ros.data import rosbag_messages as rm
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.sequence import write_sequence_meta
from olsd_ros.errors import DataFormatError, OlsdError
from olsd_ros.transforms import matrix_to_quaternion, quaternion_to_matrix

pytestmark = pytest.mark.filterwarnings("ignore:.*nominal axis permutation:UserWarning")

STORAGES = ("mcap", "sqlite3")


@pytest.fixture(scope="module")
def written(tmp_path_factory, kitti_seq) -> dict[str, Path]:
    """The real sample as a labelled bag in both storages, and an unlabelled mcap bag."""
    root = tmp_path_factory.mktemp("bags")
    out = {st: bags.write_kitti_bag(kitti_seq, root / st, storage=st, with_labels=True, progress=False)
           for st in STORAGES}
    out["plain"] = bags.write_kitti_bag(kitti_seq, root / "plain", progress=False)
    return out


@pytest.fixture(scope="module")
def frame_ids(kitti_seq) -> list[int]:
    return sorted(int(p.stem) for p in (kitti_seq / "velodyne").glob("*.bin"))


def expected_velodyne_poses(seq: Path) -> np.ndarray:
    tr = sk.velo_to_cam(sk.read_calib(seq / "calib.txt"))
    return sk.velodyne_poses(sk.read_poses(seq / "poses.txt"), tr), tr


@pytest.mark.parametrize("storage", STORAGES)
def test_bag_info_counts_topics_and_types(written, frame_ids, kitti_seq, storage):
    info = bags.bag_info(written[storage])
    assert info["storage"] == storage
    assert info["topics"] == {
        "/tf": {"type": "tf2_msgs/msg/TFMessage", "count": len(frame_ids)},
        "/odom": {"type": "nav_msgs/msg/Odometry", "count": len(frame_ids)},
        "/tf_static": {"type": "tf2_msgs/msg/TFMessage", "count": 1},
        "/velodyne_points": {"type": "sensor_msgs/msg/PointCloud2", "count": len(frame_ids)},
    }
    times = sk.read_times(kitti_seq / "times.txt")
    assert info["message_count"] == 3 * len(frame_ids) + 1
    assert info["start_ns"] == bags.KITTI_EPOCH_NS + round(times[frame_ids[0]] * 1e9)
    assert info["duration_s"] == pytest.approx(times[frame_ids[-1]] - times[frame_ids[0]], abs=1e-6)


@pytest.mark.parametrize("storage", STORAGES)
def test_clouds_equal_the_scans_labels_and_times(written, frame_ids, kitti_seq, storage):
    times = sk.read_times(kitti_seq / "times.txt")
    frames = list(bags.read_clouds(written[storage]))
    assert len(frames) == len(frame_ids)
    stamps = [f.stamp_ns for f in frames]
    assert stamps == [bags.KITTI_EPOCH_NS + round(times[i] * 1e9) for i in frame_ids]
    assert all(b > a for a, b in zip(stamps, stamps[1:], strict=False))
    for frame, frame_id in zip(frames, frame_ids, strict=True):
        scan = sk.read_scan(kitti_seq / "velodyne" / f"{frame_id:06d}.bin")
        labels = sk.read_point_labels(kitti_seq / "labels" / f"{frame_id:06d}.label")
        assert frame.frame_id == "velodyne"
        np.testing.assert_array_equal(frame.xyz, scan[:, :3])
        np.testing.assert_array_equal(frame.intensity, scan[:, 3])
        np.testing.assert_array_equal(frame.labels, labels)


def test_unlabelled_bag_has_16_byte_points(written, kitti_seq):
    first = next(bags.read_clouds(written["plain"], "/velodyne_points"))
    assert first.labels is None
    np.testing.assert_array_equal(first.xyz, sk.read_scan(kitti_seq / "velodyne" / "000000.bin")[:, :3])
    with plain_reader(written["plain"]) as reader:
        conn = next(c for c in reader.connections if c.topic == "/velodyne_points")
        msg = reader.deserialize(next(reader.messages([conn]))[2], conn.msgtype)
        assert msg.point_step == 16 and [f.name for f in msg.fields] == ["x", "y", "z", "intensity"]


def plain_reader(path: Path):
    """rosbags' AnyReader with no default typestore: the bag must carry its own message definitions."""
    from rosbags.highlevel import AnyReader

    return AnyReader([path])


@pytest.mark.parametrize("storage", STORAGES)
def test_plain_rosbags_reads_the_bag(written, storage):
    with plain_reader(written[storage]) as reader:
        seen = {}
        for conn, timestamp, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            seen.setdefault(conn.topic, []).append(msg)
            header = msg.transforms[0].header if conn.topic.startswith("/tf") else msg.header
            assert header.stamp.sec * 10**9 + header.stamp.nanosec == timestamp
        cloud = seen["/velodyne_points"][0]
        assert (cloud.height, cloud.point_step, cloud.is_bigendian) == (1, 20, False)
        assert [(f.name, f.offset, f.datatype) for f in cloud.fields] == [
            ("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("intensity", 12, 7), ("label", 16, 6)]
        assert cloud.row_step == cloud.width * 20 == len(cloud.data)
        qos = {c.topic: c.ext.offered_qos_profiles[0].durability.name for c in reader.connections}
        assert qos == {"/velodyne_points": "VOLATILE", "/tf": "VOLATILE", "/tf_static": "TRANSIENT_LOCAL",
                       "/odom": "VOLATILE"}
        static = seen["/tf_static"][0].transforms[0]
        assert (static.header.frame_id, static.child_frame_id) == ("velodyne", "camera_gray_left")


@pytest.mark.parametrize("storage", STORAGES)
def test_tf_poses_equal_velodyne_poses(written, frame_ids, kitti_seq, storage):
    poses, tr = expected_velodyne_poses(kitti_seq)
    odom = bags.read_trajectory(written[storage], "odom", "velodyne")
    assert len(odom.stamps_ns) == len(frame_ids)
    for stamp, frame_id in zip(odom.stamps_ns, frame_ids, strict=True):
        np.testing.assert_allclose(odom.pose_at(int(stamp)), poses[frame_id], atol=1e-6)
    assert np.abs(poses[frame_ids[-1]][:3, 3]).max() > 1.0  # the car moves: identity poses would fail
    mid = (int(odom.stamps_ns[1]) + int(odom.stamps_ns[2])) // 2
    np.testing.assert_allclose(odom.pose_at(mid)[:3, 3], (poses[1][:3, 3] + poses[2][:3, 3]) / 2, atol=1e-3)
    with pytest.raises(DataFormatError, match="no pose at"):
        odom.pose_at(int(odom.stamps_ns[-1]) + 1)
    from rosbags.highlevel import AnyReader

    with AnyReader([written[storage]], default_typestore=rm.typestore()) as reader:
        conns = [c for c in reader.connections if c.topic == "/odom"]
        odometry = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(connections=conns)]
    assert [(m.header.frame_id, m.child_frame_id) for m in odometry] == [("odom", "velodyne")] * len(frame_ids)
    for msg, frame_id in zip(odometry, frame_ids, strict=True):  # the same poses as /tf
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        np.testing.assert_allclose(quaternion_to_matrix([p.x, p.y, p.z], [q.x, q.y, q.z, q.w]), poses[frame_id],
                                   atol=1e-6)
    static = bags.read_trajectory(written[storage], "velodyne", "camera_gray_left")
    np.testing.assert_allclose(static.pose_at(int(static.stamps_ns[0])), np.linalg.inv(tr), atol=1e-6)


def test_quaternion_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.normal(size=4)
        q = q / np.linalg.norm(q) * np.sign(q[3])
        m = quaternion_to_matrix([1.0, 2.0, 3.0], q)
        np.testing.assert_allclose(m[:3, :3] @ m[:3, :3].T, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(matrix_to_quaternion(m), q, atol=1e-12)


def tiny_sequence(root: Path, n: int = 3, labels: bool = True) -> Path:
    rng = np.random.default_rng(1)
    for i in range(n):
        sk.write_scan(root / "velodyne" / f"{i:06d}.bin", rng.normal(0, 10, (50 + i, 4)).astype(np.float32))
        if labels and i != 1:
            sk.write_point_labels(root / "labels" / f"{i:06d}.label", rng.integers(0, 260, 50 + i))
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, 2, 3] = np.arange(n) * 0.5
    write_sequence_meta(root, poses, np.arange(n) * 0.1, sk.NOMINAL_TR_VELO_TO_CAM)
    return root


def test_stamps_near_zero_and_any_sequence(tmp_path):
    seq = tiny_sequence(tmp_path / "seq")
    out = bags.write_kitti_bag(seq, tmp_path / "bag", storage="sqlite3", topic="/kitti/velo/pointcloud",
                               frame="velo_link", epoch_ns=0, progress=False)
    frames = list(bags.read_clouds(out))
    assert [f.stamp_ns for f in frames] == [0, 100_000_000, 200_000_000]
    assert [len(f.xyz) for f in frames] == [50, 51, 52] and {f.frame_id for f in frames} == {"velo_link"}
    pose = bags.read_trajectory(out, "odom", "velo_link").pose_at(200_000_000)
    np.testing.assert_allclose(pose[:3, 3], [1.0, 0.0, 0.0], atol=1e-9)  # camera z forward = velodyne x forward


def test_missing_labels_fail_cleanly_and_leave_nothing(tmp_path):
    seq = tiny_sequence(tmp_path / "seq")
    with pytest.raises(DataFormatError, match=r"000001\.label: no labels for scan 1"):
        bags.write_kitti_bag(seq, tmp_path / "bag", with_labels=True, progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["seq"]


def test_overwrite_is_refused_unless_asked(tmp_path):
    seq = tiny_sequence(tmp_path / "seq", n=2, labels=False)
    out = bags.write_kitti_bag(seq, tmp_path / "bag", progress=False)
    before = (out / "metadata.yaml").read_text()
    with pytest.raises(OlsdError, match="a bag exists already; pass --overwrite"):
        bags.write_kitti_bag(seq, out, storage="sqlite3", progress=False)
    assert (out / "metadata.yaml").read_text() == before
    bags.write_kitti_bag(seq, out, storage="sqlite3", overwrite=True, progress=False)
    assert bags.bag_info(out)["storage"] == "sqlite3" and not (out / "bag.mcap").exists()
    (tmp_path / "notabag").mkdir()
    (tmp_path / "notabag" / "keep.txt").write_text("x")
    with pytest.raises(OlsdError, match="is not a ROS 2 bag"):
        bags.write_kitti_bag(seq, tmp_path / "notabag", overwrite=True, progress=False)
    assert (tmp_path / "notabag" / "keep.txt").is_file()
    (tmp_path / "empty").mkdir()
    bags.write_kitti_bag(seq, tmp_path / "empty", progress=False)
    assert bags.bag_info(tmp_path / "empty")["message_count"] == 7  # 2 scans: clouds, /tf, /odom; /tf_static
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bag", "empty", "notabag", "seq"]


@pytest.mark.parametrize("storage", STORAGES)
def test_truncated_bag_gives_a_clear_error(written, tmp_path, storage):
    bag = shutil.copytree(written[storage], tmp_path / "cut")
    data = next(p for p in bag.iterdir() if p.suffix in (".mcap", ".db3"))
    data.write_bytes(data.read_bytes()[: data.stat().st_size // 2])
    with pytest.raises(DataFormatError, match=r"cut: unreadable, truncated or corrupt bag"):
        list(bags.read_clouds(bag))
    with pytest.raises(DataFormatError, match=r"cut: unreadable, truncated or corrupt bag"):
        bags.bag_info(bag)


def test_corrupt_message_keeps_the_frames_before_it(written, frame_ids, tmp_path):
    bag = shutil.copytree(written["mcap"], tmp_path / "bad")
    data = bag / "mcap.mcap"
    raw = bytearray(data.read_bytes())
    # CDR of a cloud: ... frame_id "velodyne\0", 3 pad bytes, height uint32 = 1, width uint32
    pattern, heads = b"velodyne\0\0\0\0\x01\0\0\0", [raw.find(b"velodyne\0\0\0\0\x01\0\0\0")]
    while heads[-1] >= 0:
        heads.append(raw.find(pattern, heads[-1] + 1))
    heads.pop()
    assert len(heads) == len(frame_ids) == 3
    raw[heads[2] + 16: heads[2] + 20] = (10**6).to_bytes(4, "little")
    data.write_bytes(bytes(raw))
    frames = []
    with pytest.raises(DataFormatError, match=r"bad: /velodyne_points message 2: .*row_step .* is less than width"):
        frames.extend(bags.read_clouds(bag))
    assert len(frames) == 2


def test_not_a_bag_and_wrong_topic(written, tmp_path):
    with pytest.raises(DataFormatError, match="not a ROS 2 bag"):
        bags.bag_info(tmp_path)
    with pytest.raises(DataFormatError, match=r"no PointCloud2 topic '/tf'.*\['/velodyne_points'\]"):
        next(bags.read_clouds(written["mcap"], "/tf"))


def olsd(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="olsd")
    bag_cli.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


def test_cli_from_kitti_and_info(tmp_path, kitti_seq, capsys, frame_ids):
    out = tmp_path / "cli"
    assert olsd(["bag", "from-kitti", str(kitti_seq), str(out), "--storage", "sqlite3", "--with-labels",
                 "--topic", "/kitti/velo/pointcloud", "--frame", "velo_link"]) == 0
    assert "/kitti/velo/pointcloud" in capsys.readouterr().out
    frames = list(bags.read_clouds(out))
    assert frames[0].frame_id == "velo_link" and frames[0].labels is not None
    assert olsd(["bag", "info", str(out)]) == 0
    text = capsys.readouterr().out
    assert "storage:  sqlite3" in text and f"{len(frame_ids)}  sensor_msgs/msg/PointCloud2" in text
    assert olsd(["bag", "info", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["topics"]["/kitti/velo/pointcloud"]["count"] == len(frame_ids)
    with pytest.raises(OlsdError, match="--overwrite"):
        olsd(["bag", "from-kitti", str(kitti_seq), str(out)])
    assert olsd(["bag", "from-kitti", str(kitti_seq), str(out), "--overwrite"]) == 0
    assert bags.bag_info(out)["storage"] == "mcap"
