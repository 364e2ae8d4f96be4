"""Property tests of the PointCloud2 decoder against a slow field-by-field `struct` reference.

Valid layouts (random extra fields of all 8 datatypes, any field order, gaps, padded points and rows,
organised clouds, both byte orders, float32/float64 x, y, z, NaN/inf/huge values, six data containers) must
decode bit-exactly; hostile ones must raise DataFormatError with a message and nothing else. Statistics
(inputs per outcome): `pytest test/test_pointcloud2_properties.py --hypothesis-show-statistics`.
"""

from __future__ import annotations

import array
import dataclasses
import re
import struct

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.errors import DataFormatError

PROPERTY = settings(max_examples=300, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

CODES = {pc2.INT8: "b", pc2.UINT8: "B", pc2.INT16: "h", pc2.UINT16: "H", pc2.INT32: "i", pc2.UINT32: "I",
         pc2.FLOAT32: "I", pc2.FLOAT64: "Q"}
"""struct code per datatype; floats are read as their bit patterns so NaN payloads survive."""
NATIVE = {pc2.INT8: "i1", pc2.UINT8: "u1", pc2.INT16: "i2", pc2.UINT16: "u2", pc2.INT32: "i4", pc2.UINT32: "u4",
          pc2.FLOAT32: "u4", pc2.FLOAT64: "u8"}
VIEW = {pc2.FLOAT32: "f4", pc2.FLOAT64: "f8"}
SIZE = {t: struct.calcsize(c) for t, c in CODES.items()}
HOSTILE = settings(PROPERTY, max_examples=25)
FUZZ = settings(PROPERTY, max_examples=500)
EXTRA_NAMES = ("intensity", "label", "ring", "t", "rgb", "normal")
SPECIALS = (float("nan"), -float("nan"), float("inf"), -float("inf"), 0.0, -0.0, 1e300, -1e300, 3.5e38,
            3.4028234663852886e38, 1e-45, 5e-324, 2.0**24 + 1)
"""x, y, z values planted in random clouds: non-finite, signed zero, beyond / at the float32 range, denormals."""
MESSAGES = {
    "non-integer size": "must be an integer", "bad point_step": "point_step is", "bad name": "field name",
    "non-integer field": "must be an integer", "unknown datatype": "unknown datatype", "count < 1": "has count",
    "field out of bounds": "beyond point_step", "duplicate name": "appears twice", "overlapping fields": "overlap",
    "bad height/width": "must be in 0..", "row_step too small": "row_step", "not a byte buffer": "byte buffer",
    "data size mismatch": "data has .* bytes, expected", "missing x/y/z": "no field", "x/y/z not float":
    "must be FLOAT32 or FLOAT64", "label not integer": "labels must be an integer type",
}
"""What the DataFormatError of each broken rule must say."""
CONTAINERS = ("bytes", "bytearray", "memoryview", "array", "ndarray", "list")


# ---- the reference ---------------------------------------------------------------------------

def reference_bytes(data: object) -> bytes | None:
    """The bytes a container holds, or None where it is not a byte buffer."""
    if isinstance(data, bytes | bytearray | memoryview | array.array):
        return bytes(data)
    if isinstance(data, np.ndarray):
        return None if data.dtype.hasobject else data.tobytes()
    if isinstance(data, list) and all(type(v) is int and 0 <= v <= 255 for v in data):
        return bytes(data)
    return None


def layout_problem(c: pc2.PointCloud) -> str | None:
    """Why the field layout / sizes of `c` are invalid, or None (rules of sensor_msgs/PointCloud2, checked in
    the decoder's order so that the first broken rule is the one its message names)."""
    if type(c.point_step) is not int:
        return "non-integer size"
    if not 0 < c.point_step < 2**31:
        return "bad point_step"
    spans, names = [], set()
    for f in c.fields:
        if not isinstance(f.name, str) or not f.name:
            return "bad name"
        if not all(type(v) is int for v in (f.offset, f.datatype, f.count)):
            return "non-integer field"
        if f.datatype not in CODES:
            return "unknown datatype"
        if f.count < 1:
            return "count < 1"
        if f.offset < 0 or f.offset + SIZE[f.datatype] * f.count > c.point_step:
            return "field out of bounds"
        if f.name in names:
            return "duplicate name"
        names.add(f.name)
        spans.append((f.offset, f.offset + SIZE[f.datatype] * f.count))
    if any(a0 < b1 and b0 < a1 for i, (a0, a1) in enumerate(spans) for b0, b1 in spans[i + 1:]):
        return "overlapping fields"
    return size_problem(c)


def size_problem(c: pc2.PointCloud) -> str | None:
    """Why height, width, row_step or data of `c` are invalid, or None."""
    if not all(type(v) is int for v in (c.height, c.width, c.row_step)):
        return "non-integer size"
    if not (0 <= c.height < 2**32 and 0 <= c.width < 2**32):
        return "bad height/width"
    if not 0 <= c.row_step < 2**32 or c.width * c.point_step > c.row_step:
        return "row_step too small"
    data = reference_bytes(c.data)
    if data is None:
        return "not a byte buffer"
    if len(data) != c.height * c.row_step:
        return "data size mismatch"
    return None


def points_problem(c: pc2.PointCloud) -> str | None:
    """Why `read_points` must reject `c`, or None."""
    problem = layout_problem(c)
    if problem:
        return problem
    types = {f.name: f.datatype for f in c.fields}
    if any(name not in types for name in pc2.XYZ):
        return "missing x/y/z"
    if any(types[name] not in pc2.FLOAT_TYPES for name in pc2.XYZ):
        return "x/y/z not float"
    if "label" in types and types["label"] not in pc2.INTEGER_TYPES:
        return "label not integer"
    return None


def reference_column(c: pc2.PointCloud, name: str) -> np.ndarray:
    """[N, count] values of field `name` in its own datatype, read point by point with struct."""
    f = next(f for f in c.fields if f.name == name)
    data, order = reference_bytes(c.data), ">" if c.is_bigendian else "<"
    fmt = f"{order}{f.count}{CODES[f.datatype]}"
    rows = [struct.unpack_from(fmt, data, r * c.row_step + col * c.point_step + f.offset)
            for r in range(c.height) for col in range(c.width)]
    out = np.array(rows, dtype=NATIVE[f.datatype]).reshape(c.height * c.width, f.count)
    return out.view(VIEW[f.datatype]) if f.datatype in VIEW else out


def assert_same_bits(actual: np.ndarray, expected: np.ndarray) -> None:
    assert actual.dtype == expected.dtype and actual.shape == expected.shape
    assert actual.tobytes() == expected.tobytes()


# ---- strategies ------------------------------------------------------------------------------

def contained(data: bytes, kind: str) -> object:
    """`data` as one of the containers rclpy, rosbags or user code hand over."""
    return {"bytes": lambda: data, "bytearray": lambda: bytearray(data), "memoryview": lambda: memoryview(data),
            "array": lambda: array.array("B", data), "ndarray": lambda: np.frombuffer(data, np.uint8),
            "list": lambda: list(data)}[kind]()


def plant(data: bytearray, c: pc2.PointCloud, point: int, field: pc2.PointField, value: float) -> None:
    """Write a float into the first value of `field` of point `point` (row-major)."""
    row, col = divmod(point, c.width)
    at = row * c.row_step + col * c.point_step + field.offset
    dtype = (">" if c.is_bigendian else "<") + VIEW[field.datatype]
    with np.errstate(over="ignore", invalid="ignore"):
        data[at: at + SIZE[field.datatype]] = np.array(value, dtype=dtype).tobytes()


@st.composite
def field_specs(draw: st.DrawFn) -> list[tuple[str, int, int]]:
    """(name, datatype, count) of x, y, z (float32/float64) and up to four extra fields of any datatype."""
    specs = [(name, draw(st.sampled_from(pc2.FLOAT_TYPES)), draw(st.integers(1, 2))) for name in pc2.XYZ]
    for name in draw(st.lists(st.sampled_from(EXTRA_NAMES), max_size=4, unique=True)):
        types = pc2.INTEGER_TYPES if name == "label" else tuple(pc2.DATATYPES)
        specs.append((name, draw(st.sampled_from(types)), draw(st.integers(1, 3))))
    return draw(st.permutations(specs))


@st.composite
def valid_clouds(draw: st.DrawFn, min_points: int = 0) -> pc2.PointCloud:
    """A well-formed cloud: fields in random order with gaps, padded points and rows, random bytes + planted values."""
    fields, cursor = [], 0
    for name, datatype, count in draw(field_specs()):
        offset = cursor + draw(st.integers(0, 3))
        fields.append(pc2.PointField(name, offset, datatype, count))
        cursor = offset + SIZE[datatype] * count
    point_step = cursor + draw(st.integers(0, 8))
    height = draw(st.integers(1 if min_points else 0, 3))
    width = draw(st.integers(min_points, 6))
    row_step = width * point_step + draw(st.integers(0, 7))
    data = bytearray(draw(st.binary(min_size=height * row_step, max_size=height * row_step)))
    cloud = pc2.PointCloud(height, width, fields, draw(st.booleans()), point_step, row_step, b"", False)
    floats = [f for f in fields if f.datatype in pc2.FLOAT_TYPES]
    if height * width:
        plants = st.tuples(st.integers(0, height * width - 1), st.sampled_from(floats), st.sampled_from(SPECIALS))
        for point, field, value in draw(st.lists(plants, max_size=6)):
            plant(data, cloud, point, field, value)
    return dataclasses.replace(cloud, data=contained(bytes(data), draw(st.sampled_from(CONTAINERS))))


def _replace_field(c: pc2.PointCloud, i: int, **changes: object) -> pc2.PointCloud:
    fields = list(c.fields)
    fields[i] = dataclasses.replace(fields[i], **changes)
    return dataclasses.replace(c, fields=fields)


def _as_bytes(c: pc2.PointCloud) -> bytes:
    return reference_bytes(c.data)


def _any_field(c: pc2.PointCloud, d: st.DrawFn) -> int:
    return d(st.integers(0, len(c.fields) - 1))


def _xyz_field(c: pc2.PointCloud, d: st.DrawFn) -> int:
    name = d(st.sampled_from(pc2.XYZ))
    return next(i for i, f in enumerate(c.fields) if f.name == name)


def _beyond_point(c: pc2.PointCloud, d: st.DrawFn) -> pc2.PointCloud:
    i = _any_field(c, d)
    size = SIZE[c.fields[i].datatype] * c.fields[i].count
    return _replace_field(c, i, offset=c.point_step - size + d(st.integers(1, 9)))


def _overlap(c: pc2.PointCloud, d: st.DrawFn) -> pc2.PointCloud:
    first = c.fields[0]
    into = d(st.integers(0, SIZE[first.datatype] * first.count - 1))
    return _replace_field(c, d(st.integers(1, len(c.fields) - 1)), offset=first.offset + into)


def _drop_xyz(c: pc2.PointCloud, d: st.DrawFn) -> pc2.PointCloud:
    i = _xyz_field(c, d)
    return dataclasses.replace(c, fields=c.fields[:i] + c.fields[i + 1:])


MUTATIONS = {
    "truncated data": lambda c, d: dataclasses.replace(
        c, data=_as_bytes(c)[: d(st.integers(0, max(len(_as_bytes(c)) - 1, 0)))]),
    "extra data": lambda c, d: dataclasses.replace(c, data=_as_bytes(c) + d(st.binary(min_size=1, max_size=9))),
    "row_step < width x point_step": lambda c, d: dataclasses.replace(
        c, row_step=c.width * c.point_step - d(st.integers(1, c.width * c.point_step))),
    "field beyond point_step": _beyond_point,
    "negative offset": lambda c, d: _replace_field(c, _any_field(c, d), offset=d(st.integers(-9, -1))),
    "overlapping fields": _overlap,
    "missing x/y/z": _drop_xyz,
    "duplicate name": lambda c, d: _replace_field(c, d(st.integers(1, len(c.fields) - 1)), name=c.fields[0].name),
    "unknown datatype": lambda c, d: _replace_field(c, _any_field(c, d),
                                                    datatype=d(st.sampled_from((0, 9, 10, 255, -1, 2**31)))),
    "count < 1": lambda c, d: _replace_field(c, _any_field(c, d), count=d(st.integers(-3, 0))),
    "x/y/z not float": lambda c, d: _replace_field(c, _xyz_field(c, d), datatype=d(st.sampled_from(pc2.INTEGER_TYPES))),
    "height mismatch": lambda c, d: dataclasses.replace(c, height=c.height + d(st.sampled_from((-1, 1, 2, 1000)))),
    "width beyond row_step": lambda c, d: dataclasses.replace(
        c, width=c.row_step // c.point_step + d(st.integers(1, 3))),
    "bad point_step": lambda c, d: dataclasses.replace(c, point_step=d(st.sampled_from((0, -1, -16, 2**31, 2**64)))),
    "negative height/width": lambda c, d: dataclasses.replace(c, **{d(st.sampled_from(("height", "width"))): -1}),
    "non-integer size": lambda c, d: dataclasses.replace(
        c, **{d(st.sampled_from(("height", "width", "point_step", "row_step"))): d(st.sampled_from((1.5, None, "4")))}),
    "non-integer field": lambda c, d: _replace_field(
        c, _any_field(c, d),
        **{d(st.sampled_from(("offset", "datatype", "count"))): d(st.sampled_from((0.5, None, "1")))}),
    "bad name": lambda c, d: _replace_field(c, _any_field(c, d), name=d(st.sampled_from(("", None, 7)))),
    "not a byte buffer": lambda c, d: dataclasses.replace(c, data=d(st.sampled_from(
        ("text", [256], [-1], [1.5], [[1, 2]], np.array([None]), {"a": 1}, None, 3.0)))),
}


@st.composite
def hostile_clouds(draw: st.DrawFn, kind: str) -> pc2.PointCloud:
    """A valid cloud with one rule broken by the mutation `kind`."""
    mutated = MUTATIONS[kind](draw(valid_clouds(min_points=1)), draw)
    assume(points_problem(mutated) is not None)  # e.g. shortening row padding can leave a valid cloud
    return mutated


PERTURBED = ("height", "width", "point_step", "row_step", "offset", "datatype", "count")


@st.composite
def fuzzed_clouds(draw: st.DrawFn) -> pc2.PointCloud:
    """A valid cloud with up to three sizes or field attributes set to small random integers: valid or not."""
    cloud = draw(valid_clouds())
    for attribute in draw(st.lists(st.sampled_from(PERTURBED), max_size=3)):
        value = draw(st.integers(-1, 9) if attribute == "datatype" else st.integers(-2, 40))
        if attribute in ("offset", "datatype", "count"):
            cloud = _replace_field(cloud, _any_field(cloud, draw), **{attribute: value})
        else:
            cloud = dataclasses.replace(cloud, **{attribute: value})
    return cloud


# ---- properties ------------------------------------------------------------------------------

def assert_decodes_like_reference(cloud: pc2.PointCloud) -> None:
    """read_points, cloud_to_array and cloud_to_structured agree bit-exactly with the reference."""
    points = pc2.read_points(cloud)
    n = cloud.height * cloud.width
    assert len(points) == n and points.xyz.dtype == np.float32
    with np.errstate(over="ignore", invalid="ignore"):
        xyz = np.concatenate([reference_column(cloud, name)[:, :1].astype(np.float32) for name in pc2.XYZ], axis=1)
    assert_same_bits(points.xyz, xyz)
    names = [f.name for f in cloud.fields]
    if "intensity" in names:
        with np.errstate(over="ignore", invalid="ignore"):
            assert_same_bits(points.intensity, reference_column(cloud, "intensity")[:, 0].astype(np.float32))
    else:
        assert points.intensity is None
    if "label" in names:
        raw = reference_column(cloud, "label")[:, 0]
        assert points.label.tolist() == [int(v) & 0xFFFFFFFF for v in raw]
    else:
        assert points.label is None
    everything = pc2.cloud_to_array(cloud, names, np.float64)
    with np.errstate(invalid="ignore"):
        columns = [reference_column(cloud, name).astype(np.float64) for name in names]
    assert_same_bits(everything, np.concatenate(columns, axis=1))
    structured = pc2.cloud_to_structured(cloud).reshape(-1)
    for f in cloud.fields:
        native = structured[f.name].astype(structured.dtype.fields[f.name][0].base.newbyteorder("="))
        assert_same_bits(native.reshape(n, f.count), reference_column(cloud, f.name).astype(native.dtype))


@PROPERTY
@given(valid_clouds())
def test_valid_layouts_decode_bit_exactly(cloud):
    assert points_problem(cloud) is None
    event(f"points: {'0' if not cloud.height * cloud.width else '>0'}, height {'1' if cloud.height == 1 else '!=1'}")
    event(f"xyz types: {sorted({f.datatype for f in cloud.fields if f.name in pc2.XYZ})}")
    event(f"data: {type(cloud.data).__name__}")
    assert_decodes_like_reference(cloud)


def assert_rejected_for(cloud: pc2.PointCloud, problem: str) -> None:
    with pytest.raises(DataFormatError) as raised:
        pc2.read_points(cloud)
    assert type(raised.value) is DataFormatError
    assert re.match(rf"PointCloud2: .*{MESSAGES[problem]}", str(raised.value)), (problem, str(raised.value))


@pytest.mark.parametrize("kind", sorted(MUTATIONS))
@HOSTILE
@given(data=st.data())
def test_hostile_clouds_raise_data_format_error(kind, data):
    cloud = data.draw(hostile_clouds(kind))
    problem = points_problem(cloud)
    event(f"rejected as: {problem}")
    assert_rejected_for(cloud, problem)


@FUZZ
@given(fuzzed_clouds())
def test_any_cloud_parses_like_the_reference_or_raises_data_format_error(cloud):
    problem = points_problem(cloud)
    event(f"outcome: {problem or 'parsed'}")
    if problem is None:
        assert_decodes_like_reference(cloud)
    else:
        assert_rejected_for(cloud, problem)


def test_overlapping_fields_are_named():
    cloud = pc2.pack_columns([("x", [1.0], pc2.FLOAT32), ("y", [2.0], pc2.FLOAT32), ("z", [3.0], pc2.FLOAT32)])
    cloud = _replace_field(cloud, 2, offset=6)
    with pytest.raises(DataFormatError, match=r"fields 'y' and 'z' overlap \(byte 6 < 8\)"):
        pc2.read_points(cloud)


def test_huge_point_step_of_an_empty_cloud_is_rejected_not_crashed():
    cloud = pc2.PointCloud(0, 0, [pc2.PointField(n, 4 * i, pc2.FLOAT32) for i, n in enumerate("xyz")], False,
                           2**40, 0, b"", True)
    with pytest.raises(DataFormatError, match=r"point_step is 1099511627776; it must be in 1\.\.2147483647"):
        pc2.read_points(cloud)
