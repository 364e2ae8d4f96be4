"""sensor_msgs/PointCloud2 <-> numpy, without ROS: vectorized through numpy structured dtypes.

Decoding works on any message-like object with `height, width, fields (name, offset, datatype, count),
is_bigendian, point_step, row_step, data, is_dense` (rclpy or rosbags messages, or `PointCloud`).
Points are returned in row-major order (row 0 first), N = height * width. Coordinates in m.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from olsd_ros.errors import DataFormatError

INT8, UINT8, INT16, UINT16, INT32, UINT32, FLOAT32, FLOAT64 = range(1, 9)
"""sensor_msgs/PointField datatype constants."""

DATATYPES: dict[int, tuple[str, np.dtype]] = {
    INT8: ("INT8", np.dtype("i1")),
    UINT8: ("UINT8", np.dtype("u1")),
    INT16: ("INT16", np.dtype("i2")),
    UINT16: ("UINT16", np.dtype("u2")),
    INT32: ("INT32", np.dtype("i4")),
    UINT32: ("UINT32", np.dtype("u4")),
    FLOAT32: ("FLOAT32", np.dtype("f4")),
    FLOAT64: ("FLOAT64", np.dtype("f8")),
}
"""datatype -> (name, numpy dtype in native order; byte order is applied per message)."""

FLOAT_TYPES = (FLOAT32, FLOAT64)
INTEGER_TYPES = (INT8, UINT8, INT16, UINT16, INT32, UINT32)
XYZ = ("x", "y", "z")


@dataclass(frozen=True)
class PointField:
    """One field of a point: `count` values of `datatype` at byte `offset`."""

    name: str
    offset: int
    datatype: int
    count: int = 1


@dataclass
class PointCloud:
    """A PointCloud2 without its header; `data` holds height * row_step bytes."""

    height: int
    width: int
    fields: list[PointField]
    is_bigendian: bool
    point_step: int
    row_step: int
    data: bytes
    is_dense: bool


@dataclass
class Points:
    """Decoded points: xyz float32 [N, 3] m, intensity float32 [N] or None, label uint32 [N] or None."""

    xyz: np.ndarray
    intensity: np.ndarray | None = None
    label: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.xyz)

    def scan(self) -> np.ndarray:
        """float32 [N, 4] x, y, z, intensity (SemanticKITTI layout; intensity 0 when the cloud has none)."""
        intensity = np.zeros(len(self.xyz), np.float32) if self.intensity is None else self.intensity
        return np.column_stack([self.xyz, intensity]).astype(np.float32, copy=False)


def _type_name(datatype: int) -> str:
    return f"{DATATYPES[datatype][0]} ({datatype})" if datatype in DATATYPES else f"unknown ({datatype})"


UINT32_MAX = 2**32 - 1
MAX_POINT_STEP = 2**31 - 1
"""The largest point_step numpy can describe (its itemsize limit), in bytes."""


def _integer(value: Any, what: str) -> int:
    """`value` as a Python int (numpy integers too); DataFormatError for floats, None, strings."""
    try:
        return operator.index(value)
    except TypeError:
        raise DataFormatError(f"PointCloud2: {what} is {value!r}; it must be an integer") from None


def _checked_field(f: Any, point_step: int, order: str) -> tuple[str, np.dtype, int, int]:
    """(name, numpy dtype, offset, end byte) of one field, validated against point_step."""
    name = f.name
    if not isinstance(name, str) or not name:
        raise DataFormatError(f"PointCloud2: field name {name!r} is not a non-empty string; name every field")
    datatype = _integer(f.datatype, f"the datatype of field {name!r}")
    count = _integer(f.count, f"the count of field {name!r}")
    offset = _integer(f.offset, f"the offset of field {name!r}")
    if datatype not in DATATYPES:
        raise DataFormatError(
            f"PointCloud2: field {name!r} has unknown datatype {datatype}; expected 1..8 (INT8..FLOAT64)"
        )
    if count < 1:
        raise DataFormatError(f"PointCloud2: field {name!r} has count {count}; expected >= 1")
    base = DATATYPES[datatype][1].newbyteorder(order)
    end = offset + base.itemsize * count
    if offset < 0 or end > point_step:
        raise DataFormatError(
            f"PointCloud2: field {name!r} ({_type_name(datatype)} x{count} at offset {offset}) "
            f"spans bytes {offset}..{end}, beyond point_step {point_step}"
        )
    return name, (base if count == 1 else np.dtype((base, (count,)))), offset, end


def _check_overlaps(spans: list[tuple[int, int, str]]) -> None:
    """DataFormatError if two fields' byte ranges [start, end) intersect."""
    spans = sorted(spans)
    for (_, end, name), (start, _, other) in zip(spans, spans[1:], strict=False):
        if start < end:
            raise DataFormatError(
                f"PointCloud2: fields {name!r} and {other!r} overlap (byte {start} < {end}); fix the field offsets"
            )


def point_dtype(fields: Sequence[Any], point_step: int, is_bigendian: bool = False) -> np.dtype:
    """The structured dtype of one point (itemsize = point_step), validating every field.

    Fields must have unique non-empty names, known datatypes, count >= 1 and disjoint byte ranges inside
    the point; DataFormatError says which rule a layout breaks.
    """
    point_step = _integer(point_step, "point_step")
    if not 0 < point_step <= MAX_POINT_STEP:
        raise DataFormatError(f"PointCloud2: point_step is {point_step}; it must be in 1..{MAX_POINT_STEP}")
    order = ">" if is_bigendian else "<"
    names, formats, offsets, spans = [], [], [], []
    for f in fields:
        name, dtype, offset, end = _checked_field(f, point_step, order)
        if name in names:
            raise DataFormatError(f"PointCloud2: field {name!r} appears twice; field names must be unique")
        names.append(name)
        formats.append(dtype)
        offsets.append(offset)
        spans.append((offset, end, name))
    _check_overlaps(spans)
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": point_step})


def _byte_buffer(data: Any) -> np.ndarray:
    """uint8 [B] view of `data` (bytes, memoryview, array.array('B'), ndarray or a list of ints 0..255)."""
    if isinstance(data, np.ndarray):
        if data.dtype.hasobject:
            raise DataFormatError(
                f"PointCloud2: data is an array of {data.dtype}, not a byte buffer; pass bytes or uint8"
            )
        return np.ascontiguousarray(data.reshape(-1)).view(np.uint8)
    try:
        return np.frombuffer(data, dtype=np.uint8)
    except TypeError:
        pass
    try:
        values = np.asarray(data)
    except ValueError:
        values = None
    if values is not None and values.size == 0 and values.ndim == 1:
        return np.zeros(0, np.uint8)
    if (values is None or values.ndim != 1 or values.dtype == bool or not np.issubdtype(values.dtype, np.integer)
            or values.min() < 0 or values.max() > 255):
        raise DataFormatError(
            f"PointCloud2: data is a {type(data).__name__} that is not a byte buffer; expected bytes or uint8 values"
        )
    return values.astype(np.uint8)


def _shape(msg: Any) -> tuple[int, int, int, int]:
    """(height, width, point_step, row_step) of `msg`, checked for sign and row size."""
    height, width = _integer(msg.height, "height"), _integer(msg.width, "width")
    point_step, row_step = _integer(msg.point_step, "point_step"), _integer(msg.row_step, "row_step")
    if not (0 <= height <= UINT32_MAX and 0 <= width <= UINT32_MAX):
        raise DataFormatError(f"PointCloud2: height {height} and width {width} must be in 0..{UINT32_MAX} (uint32)")
    if not 0 <= row_step <= UINT32_MAX or width * point_step > row_step:
        raise DataFormatError(
            f"PointCloud2: row_step {row_step} is less than width {width} x point_step {point_step} "
            f"= {width * point_step} bytes"
        )
    return height, width, point_step, row_step


def cloud_to_structured(msg: Any) -> np.ndarray:
    """Structured [height, width] read-only view of the points of `msg` (row padding skipped, no copy).

    DataFormatError for a bad field layout, a row_step below width x point_step, or data that is not exactly
    height x row_step bytes.
    """
    dtype = point_dtype(msg.fields, msg.point_step, bool(msg.is_bigendian))
    height, width, point_step, row_step = _shape(msg)
    buf = _byte_buffer(msg.data)
    if buf.size != row_step * height:
        raise DataFormatError(
            f"PointCloud2: data has {buf.size} bytes, expected row_step {row_step} x height {height} "
            f"= {row_step * height} (truncated or mis-sized message)"
        )
    if height * width == 0:
        return np.zeros((height, width), dtype)
    view = np.ndarray((height, width), dtype=dtype, buffer=buf, strides=(row_step, point_step))
    view.flags.writeable = False
    return view


def _field(points: np.ndarray, name: str) -> np.ndarray:
    if name not in (points.dtype.names or ()):
        raise DataFormatError(
            f"PointCloud2: no field {name!r}; the cloud has fields {list(points.dtype.names or ())}"
        )
    sub = points.dtype.fields[name][0]
    return points[name].reshape(points.size, int(np.prod(sub.shape, dtype=int)))


def cloud_to_array(msg: Any, fields: Sequence[str] = XYZ, dtype: DTypeLike = np.float32) -> np.ndarray:
    """[N, C] array of the named fields cast to `dtype` (a field with count k gives k columns)."""
    points = cloud_to_structured(msg)
    with np.errstate(over="ignore", invalid="ignore"):
        return np.concatenate([_field(points, name).astype(dtype) for name in fields], axis=1)


def read_points(msg: Any) -> Points:
    """xyz (float32/float64 fields), `intensity` (any numeric) and `label` (any integer) fields of `msg`.

    Only the first value of a field with count > 1 is used. float64 coordinates beyond the float32 range
    become +-inf (dropped by `drop_non_finite`); labels are cast to uint32 (negative ids wrap).
    """
    points = cloud_to_structured(msg)
    types = {f.name: int(f.datatype) for f in msg.fields}
    for name in XYZ:
        if name not in types:
            raise DataFormatError(
                f"PointCloud2: no field {name!r}; a point cloud needs x, y, z (fields: {list(types)})"
            )
        if types[name] not in FLOAT_TYPES:
            raise DataFormatError(
                f"PointCloud2: field {name!r} is {_type_name(types[name])}; x, y, z must be FLOAT32 or FLOAT64"
            )
    if "label" in types and types["label"] not in INTEGER_TYPES:
        raise DataFormatError(
            f"PointCloud2: field 'label' is {_type_name(types['label'])}; labels must be an integer type"
        )
    with np.errstate(over="ignore", invalid="ignore"):  # each axis cast on its own keeps NaN payloads
        xyz = np.concatenate([_field(points, name)[:, :1].astype(np.float32) for name in XYZ], axis=1)
        intensity = _field(points, "intensity")[:, 0].astype(np.float32) if "intensity" in types else None
    label = _field(points, "label")[:, 0].astype(np.uint32) if "label" in types else None
    return Points(xyz, intensity, label)


def drop_non_finite(points: Points) -> Points:
    """The points whose x, y and z are all finite (NaN/inf rows removed), intensity and label alike."""
    keep = np.isfinite(points.xyz).all(axis=1)
    if keep.all():
        return points

    def select(a: np.ndarray | None) -> np.ndarray | None:
        return None if a is None else a[keep]

    return Points(points.xyz[keep], select(points.intensity), select(points.label))


class Column(NamedTuple):
    """A named column for `pack_columns`: values [N] or [N, count], stored as `datatype`."""

    name: str
    values: ArrayLike
    datatype: int


def pack_columns(columns: Sequence[Column | tuple[str, ArrayLike, int]], height: int = 1,
                 point_step: int | None = None, is_bigendian: bool = False) -> PointCloud:
    """Pack columns of N = height * width points into a PointCloud, fields back to back in the order given.

    `point_step` defaults to the packed size (16 for x, y, z, intensity float32); a larger one pads each point.
    `is_dense` is False when any of x, y, z is non-finite.
    """
    columns = [Column(*c) for c in columns]
    n = len(np.asarray(columns[0].values)) if columns else 0
    if height < 1 or n % height:
        raise DataFormatError(f"pack_columns: {n} points do not fill {height} rows")
    fields, offset = [], 0
    for c in columns:
        if c.datatype not in DATATYPES:
            raise DataFormatError(f"pack_columns: column {c.name!r} has unknown datatype {c.datatype}")
        values = np.asarray(c.values)
        if len(values) != n or values.ndim not in (1, 2):
            raise DataFormatError(
                f"pack_columns: column {c.name!r} has shape {values.shape}, expected [{n}] or [{n}, k]"
            )
        count = 1 if values.ndim == 1 else values.shape[1]
        fields.append(PointField(c.name, offset, c.datatype, count))
        offset += DATATYPES[c.datatype][1].itemsize * count
    step = offset if point_step is None else point_step
    if step < offset:
        raise DataFormatError(f"pack_columns: point_step {step} is less than the {offset} bytes of the fields")
    out = np.zeros(n, point_dtype(fields, step, is_bigendian))
    for c in columns:
        out[c.name] = c.values
    dense = all(np.isfinite(out[name]).all() for name in XYZ if name in out.dtype.names)
    return PointCloud(height, n // height, fields, is_bigendian, step, step * (n // height), out.tobytes(), dense)


def kitti_columns(scan: np.ndarray, labels: np.ndarray | None = None) -> list[Column]:
    """Columns x, y, z, intensity float32 (16-byte points) from a [N, 4] scan, plus label uint32 if given."""
    scan = np.asarray(scan)
    columns = [Column(name, scan[:, i], FLOAT32) for i, name in enumerate((*XYZ, "intensity"))]
    if labels is not None:
        columns.append(Column("label", labels, UINT32))
    return columns


def pack_rgb(rgb: ArrayLike) -> np.ndarray:
    """float32 [N] RViz-style packed colours (0x00RRGGBB bit pattern) from uint8 [N, 3] r, g, b."""
    rgb = np.asarray(rgb, dtype=np.uint32)
    return ((rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]).astype(np.uint32).view(np.float32)
