"""sensor_msgs/PointCloud2 <-> numpy, without ROS: vectorized through numpy structured dtypes.

Decoding works on any message-like object with `height, width, fields (name, offset, datatype, count),
is_bigendian, point_step, row_step, data, is_dense` (rclpy or rosbags messages, or `PointCloud`).
Points are returned in row-major order (row 0 first), N = height * width. Coordinates in m.
"""

from __future__ import annotations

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


def point_dtype(fields: Sequence[Any], point_step: int, is_bigendian: bool = False) -> np.dtype:
    """The structured dtype of one point (itemsize = point_step), validating every field."""
    if point_step <= 0:
        raise DataFormatError(f"PointCloud2: point_step is {point_step}; it must be > 0")
    order = ">" if is_bigendian else "<"
    names, formats, offsets = [], [], []
    for f in fields:
        if f.datatype not in DATATYPES:
            raise DataFormatError(
                f"PointCloud2: field {f.name!r} has unknown datatype {f.datatype}; expected 1..8 (INT8..FLOAT64)"
            )
        if f.name in names:
            raise DataFormatError(f"PointCloud2: field {f.name!r} appears twice; field names must be unique")
        if f.count < 1:
            raise DataFormatError(f"PointCloud2: field {f.name!r} has count {f.count}; expected >= 1")
        base = DATATYPES[f.datatype][1].newbyteorder(order)
        end = f.offset + base.itemsize * f.count
        if f.offset < 0 or end > point_step:
            raise DataFormatError(
                f"PointCloud2: field {f.name!r} ({_type_name(f.datatype)} x{f.count} at offset {f.offset}) "
                f"spans bytes {f.offset}..{end}, beyond point_step {point_step}"
            )
        names.append(f.name)
        formats.append(base if f.count == 1 else (base, (f.count,)))
        offsets.append(f.offset)
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": point_step})


def _byte_buffer(data: Any) -> np.ndarray:
    """uint8 [B] view of `data` (bytes, memoryview, array.array('B'), uint8 ndarray or a list of ints)."""
    if isinstance(data, np.ndarray):
        return np.ascontiguousarray(data.reshape(-1)).view(np.uint8)
    try:
        return np.frombuffer(data, dtype=np.uint8)
    except TypeError:
        return np.asarray(data, dtype=np.uint8)


def cloud_to_structured(msg: Any) -> np.ndarray:
    """Structured [height, width] read-only view of the points of `msg` (row padding skipped, no copy)."""
    dtype = point_dtype(msg.fields, msg.point_step, bool(msg.is_bigendian))
    height, width, row_step = int(msg.height), int(msg.width), int(msg.row_step)
    if height < 0 or width < 0:
        raise DataFormatError(f"PointCloud2: height {height} and width {width} must be >= 0")
    if width * msg.point_step > row_step:
        raise DataFormatError(
            f"PointCloud2: row_step {row_step} is less than width {width} x point_step {msg.point_step} "
            f"= {width * msg.point_step} bytes"
        )
    buf = _byte_buffer(msg.data)
    if buf.size != row_step * height:
        raise DataFormatError(
            f"PointCloud2: data has {buf.size} bytes, expected row_step {row_step} x height {height} "
            f"= {row_step * height} (truncated or mis-sized message)"
        )
    if height * width == 0:
        return np.zeros((height, width), dtype)
    view = np.ndarray((height, width), dtype=dtype, buffer=buf, strides=(row_step, msg.point_step))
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
    return np.concatenate([_field(points, name).astype(dtype) for name in fields], axis=1)


def _datatypes(msg: Any) -> dict[str, int]:
    return {f.name: f.datatype for f in msg.fields}


def read_points(msg: Any) -> Points:
    """xyz (float32/float64 fields), `intensity` (any numeric) and `label` (any integer) fields of `msg`."""
    types = _datatypes(msg)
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
    points = cloud_to_structured(msg)
    xyz = np.concatenate([_field(points, name)[:, :1] for name in XYZ], axis=1).astype(np.float32)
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
