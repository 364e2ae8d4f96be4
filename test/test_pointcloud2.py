import dataclasses
import struct

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.errors import DataFormatError

REAL_FIELDS = {"x": (0, "<f4"), "y": (4, "<f4"), "z": (8, "<f4"), "intensity": (12, "<f4"),
               "ring": (16, "<u2"), "timestamp": (18, "<f8")}


@pytest.fixture(scope="module")
def real_msg(real_cloud_path):
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_JAZZY).deserialize_cdr(real_cloud_path.read_bytes(), "sensor_msgs/msg/PointCloud2")


def reference_column(msg, name: str) -> np.ndarray:
    """One field of every point, read with explicit strides (independent of the structured dtype)."""
    offset, fmt = REAL_FIELDS[name]
    data = bytes(msg.data)
    return np.ndarray((msg.width,), dtype=fmt, buffer=data, offset=offset, strides=(msg.point_step,))


def test_real_message_decodes_like_a_field_by_field_reference(real_msg):
    assert (real_msg.point_step, real_msg.width, real_msg.height) == (26, 64_000, 1)
    points = pc2.read_points(real_msg)
    assert points.xyz.shape == (64_000, 3) and points.xyz.dtype == np.float32
    for i, name in enumerate("xyz"):
        np.testing.assert_array_equal(points.xyz[:, i], reference_column(real_msg, name))
    np.testing.assert_array_equal(points.intensity, reference_column(real_msg, "intensity"))
    assert points.label is None
    ring_time = pc2.cloud_to_array(real_msg, ("ring", "timestamp"), np.float64)
    np.testing.assert_array_equal(ring_time[:, 0], reference_column(real_msg, "ring"))
    np.testing.assert_array_equal(ring_time[:, 1], reference_column(real_msg, "timestamp"))
    data = bytes(real_msg.data)
    for i in np.random.default_rng(0).choice(64_000, 200, replace=False):
        x, y, z, intensity, ring, stamp = struct.unpack_from("<ffffHd", data, 26 * int(i))
        assert tuple(points.xyz[i]) == (np.float32(x), np.float32(y), np.float32(z))
        assert points.intensity[i] == np.float32(intensity) and ring_time[i, 0] == ring and ring_time[i, 1] == stamp
    assert len(np.unique(ring_time[:, 0])) == 32  # a 32-ring sensor: a wrong offset would scramble this


def random_scan(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    scan = rng.normal(0, 20, (n, 4)).astype(np.float32)
    return scan, rng.integers(0, 2**32, n, dtype=np.uint32)


def assert_decodes_to(cloud, scan, labels) -> None:
    points = pc2.read_points(cloud)
    np.testing.assert_array_equal(points.xyz, scan[:, :3])
    np.testing.assert_array_equal(points.intensity, scan[:, 3])
    np.testing.assert_array_equal(points.scan(), scan)
    if labels is None:
        assert points.label is None
    else:
        assert points.label.dtype == np.uint32
        np.testing.assert_array_equal(points.label, labels)


@pytest.mark.parametrize(("point_step", "with_labels", "bigendian", "expected_step"), [
    (None, False, False, 16), (None, True, False, 20), (32, False, False, 32), (32, True, True, 32),
    (None, True, True, 20),
])
def test_round_trip(point_step, with_labels, bigendian, expected_step):
    scan, labels = random_scan(1000)
    labels = labels if with_labels else None
    cloud = pc2.pack_columns(pc2.kitti_columns(scan, labels), point_step=point_step, is_bigendian=bigendian)
    assert (cloud.point_step, cloud.height, cloud.width) == (expected_step, 1, 1000)
    assert cloud.row_step == 1000 * expected_step
    assert len(cloud.data) == 1000 * expected_step and cloud.is_dense
    first_x = struct.unpack_from(">f" if bigendian else "<f", cloud.data, 0)[0]
    assert np.float32(first_x) == scan[0, 0]
    assert_decodes_to(cloud, scan, labels)


def test_organised_cloud_with_row_padding():
    height, width, pad = 8, 50, 12
    scan, labels = random_scan(height * width, seed=1)
    dense = pc2.pack_columns(pc2.kitti_columns(scan, labels), height=height)
    assert (dense.height, dense.width) == (height, width)
    rows = np.frombuffer(dense.data, np.uint8).reshape(height, dense.row_step)
    padded = np.concatenate([rows, np.full((height, pad), 0xAB, np.uint8)], axis=1)
    cloud = dataclasses.replace(dense, row_step=dense.row_step + pad, data=padded.tobytes())
    assert_decodes_to(cloud, scan, labels)
    assert pc2.cloud_to_structured(cloud).shape == (height, width)


def test_extra_fields_float64_xyz_and_count():
    rng = np.random.default_rng(2)
    xyz, normals = rng.normal(size=(100, 3)), rng.normal(size=(100, 3)).astype(np.float32)
    ring = rng.integers(0, 64, 100).astype(np.uint16)
    cloud = pc2.pack_columns([("ring", ring, pc2.UINT16), ("x", xyz[:, 0], pc2.FLOAT64), ("y", xyz[:, 1], pc2.FLOAT64),
                              ("z", xyz[:, 2], pc2.FLOAT64), ("normal", normals, pc2.FLOAT32)])
    assert cloud.point_step == 2 + 24 + 12 and cloud.fields[-1] == pc2.PointField("normal", 26, pc2.FLOAT32, 3)
    points = pc2.read_points(cloud)
    np.testing.assert_array_equal(points.xyz, xyz.astype(np.float32))
    assert points.intensity is None and points.scan()[:, 3].tolist() == [0.0] * 100
    np.testing.assert_array_equal(pc2.cloud_to_array(cloud, ("normal",)), normals)
    np.testing.assert_array_equal(pc2.cloud_to_array(cloud, ("x", "y", "z"), np.float64), xyz)
    np.testing.assert_array_equal(pc2.cloud_to_array(cloud, ("ring",), np.uint16)[:, 0], ring)


def test_rclpy_message_and_plain_list_data():
    from sensor_msgs.msg import PointCloud2, PointField

    scan, labels = random_scan(300, seed=3)
    cloud = pc2.pack_columns(pc2.kitti_columns(scan, labels))
    msg = PointCloud2(height=cloud.height, width=cloud.width, is_bigendian=False, point_step=cloud.point_step,
                      row_step=cloud.row_step, is_dense=True,
                      fields=[PointField(name=f.name, offset=f.offset, datatype=f.datatype, count=f.count)
                              for f in cloud.fields])
    msg.data = cloud.data
    assert_decodes_to(msg, scan, labels)
    assert_decodes_to(dataclasses.replace(cloud, data=list(cloud.data)), scan, labels)


def test_non_finite_points_decode_faithfully_and_can_be_dropped():
    scan, labels = random_scan(10, seed=4)
    scan[2, 0], scan[5, 2], scan[7, 1] = np.nan, np.inf, -np.inf
    cloud = pc2.pack_columns(pc2.kitti_columns(scan, labels))
    assert not cloud.is_dense
    points = pc2.read_points(cloud)
    assert np.isnan(points.xyz[2, 0]) and points.xyz[5, 2] == np.inf and points.xyz[7, 1] == -np.inf
    finite = pc2.drop_non_finite(points)
    keep = [0, 1, 3, 4, 6, 8, 9]
    np.testing.assert_array_equal(finite.xyz, scan[keep, :3])
    np.testing.assert_array_equal(finite.label, labels[keep])
    np.testing.assert_array_equal(finite.intensity, scan[keep, 3])


def test_empty_cloud():
    cloud = pc2.pack_columns(pc2.kitti_columns(np.zeros((0, 4), np.float32)))
    points = pc2.read_points(cloud)
    assert points.xyz.shape == (0, 3) and len(points) == 0


def test_pack_rgb():
    packed = pc2.pack_rgb([[255, 0, 0], [1, 2, 3]])
    assert packed.dtype == np.float32 and packed.view(np.uint32).tolist() == [0xFF0000, 0x010203]
    cloud = pc2.pack_columns([("x", [1.0, 2.0], pc2.FLOAT32), ("y", [0.0, 0.0], pc2.FLOAT32),
                              ("z", [0.0, 0.0], pc2.FLOAT32), ("label", [10, 40], pc2.UINT32),
                              ("rgb", packed, pc2.FLOAT32)])
    assert cloud.point_step == 20
    assert pc2.cloud_to_structured(cloud)["rgb"].view(np.uint32).ravel().tolist() == [0xFF0000, 0x010203]
    assert pc2.read_points(cloud).label.tolist() == [10, 40]


def good_cloud() -> pc2.PointCloud:
    scan, labels = random_scan(20, seed=5)
    return pc2.pack_columns(pc2.kitti_columns(scan, labels))


def with_field(cloud, field_name, **changes):
    fields = [dataclasses.replace(f, **changes) if f.name == field_name else f for f in cloud.fields]
    return dataclasses.replace(cloud, fields=fields)


@pytest.mark.parametrize(("mutate", "message"), [
    (lambda c: dataclasses.replace(c, fields=c.fields[:2] + c.fields[3:]), r"no field 'z'.*needs x, y, z"),
    (lambda c: with_field(c, "intensity", datatype=9), r"field 'intensity' has unknown datatype 9"),
    (lambda c: with_field(c, "label", offset=18),
     r"field 'label' \(UINT32 \(6\) x1 at offset 18\) spans bytes 18..22, beyond point_step 20"),
    (lambda c: with_field(c, "x", count=0), r"field 'x' has count 0"),
    (lambda c: with_field(c, "intensity", name="label"), r"field 'label' appears twice"),
    (lambda c: with_field(c, "x", datatype=pc2.INT32), r"field 'x' is INT32 \(5\); x, y, z must be FLOAT32 or FLOAT64"),
    (lambda c: with_field(c, "label", datatype=pc2.FLOAT32),
     r"field 'label' is FLOAT32 \(7\); labels must be an integer"),
    (lambda c: dataclasses.replace(c, row_step=c.row_step - 1), r"row_step 399 is less than width 20 x point_step 20"),
    (lambda c: dataclasses.replace(c, data=c.data[:-7]),
     r"data has 393 bytes, expected row_step 400 x height 1 = 400 \(truncated"),
    (lambda c: dataclasses.replace(c, data=c.data + b"\0"), r"data has 401 bytes, expected .* = 400"),
    (lambda c: dataclasses.replace(c, height=2), r"data has 400 bytes, expected row_step 400 x height 2 = 800"),
    (lambda c: dataclasses.replace(c, point_step=0), r"point_step is 0"),
])
def test_malformed_clouds_are_rejected(mutate, message):
    good = good_cloud()
    pc2.read_points(good)
    with pytest.raises(DataFormatError, match=message):
        pc2.read_points(mutate(good))


def test_cloud_to_array_names_a_missing_field():
    with pytest.raises(DataFormatError, match=r"no field 'ring'; the cloud has fields \['x', 'y', 'z'"):
        pc2.cloud_to_array(good_cloud(), ("x", "ring"))


@settings(max_examples=40, deadline=None)
@given(n_rows=st.integers(1, 4), width=st.integers(0, 30), pad=st.integers(0, 9), row_pad=st.integers(0, 9),
       bigendian=st.booleans(), labelled=st.booleans(), order=st.permutations(range(4)), seed=st.integers(0, 99))
def test_round_trip_property(n_rows, width, pad, row_pad, bigendian, labelled, order, seed):
    scan, labels = random_scan(n_rows * width, seed)
    columns = pc2.kitti_columns(scan, labels if labelled else None)
    columns = [columns[i] for i in order] + columns[4:]
    packed = pc2.pack_columns(columns, height=n_rows, is_bigendian=bigendian)
    cloud = pc2.pack_columns(columns, height=n_rows, point_step=packed.point_step + pad, is_bigendian=bigendian)
    rows = np.frombuffer(cloud.data, np.uint8).reshape(n_rows, cloud.row_step)
    rows = np.concatenate([rows, np.zeros((n_rows, row_pad), np.uint8)], axis=1)
    cloud = dataclasses.replace(cloud, row_step=cloud.row_step + row_pad, data=rows.tobytes())
    assert_decodes_to(cloud, scan, labels if labelled else None)
