"""SemanticKITTI file formats, read and written exactly.

- scans `velodyne/*.bin`: float32 [N, 4] (x, y, z, intensity), sensor frame, m;
- point labels `labels/*.label`: uint32 [N], semantic id in the low 16 bits, instance in the high;
- voxel files `voxels/*.bin|.invalid|.occluded`: bool grids bit-packed MSB first;
  `voxels/*.label`: uint16 raw ids; all flattened with x outermost and z fastest;
- `poses.txt` (3x4 rows, camera frame), `calib.txt` (P0..P3, Tr velo->cam), `times.txt` (s).
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from olsd_ros.data.atomic import write_bytes, write_text
from olsd_ros.errors import DataFormatError

PathLike = str | os.PathLike


def _read(path: PathLike, dtype: np.dtype, what: str) -> np.ndarray:
    path = Path(path)
    if not path.is_file():
        raise DataFormatError(f"{path}: no such {what} file")
    data = path.read_bytes()
    itemsize = np.dtype(dtype).itemsize
    if len(data) % itemsize:
        raise DataFormatError(f"{path}: {len(data)} bytes is not a whole number of {dtype} values ({what})")
    return np.frombuffer(data, dtype=dtype).copy()


def read_scan(path: PathLike) -> np.ndarray:
    """float32 [N, 4] x, y, z, intensity."""
    raw = _read(path, np.float32, "scan")
    if raw.size % 4:
        raise DataFormatError(f"{path}: {raw.size} floats is not a multiple of 4 (x, y, z, intensity); truncated?")
    return raw.reshape(-1, 4)


def write_scan(path: PathLike, scan: np.ndarray) -> None:
    scan = np.asarray(scan, dtype=np.float32)
    if scan.ndim != 2 or scan.shape[1] != 4:
        raise DataFormatError(f"{path}: a scan is [N, 4] (x, y, z, intensity), got {scan.shape}")
    write_bytes(path, scan.tobytes())


def read_point_labels(path: PathLike, num_points: int | None = None) -> np.ndarray:
    """uint32 [N] raw labels (semantic = value & 0xFFFF, instance = value >> 16)."""
    labels = _read(path, np.uint32, "point label")
    if num_points is not None and labels.size != num_points:
        raise DataFormatError(f"{path}: {labels.size} labels for a scan of {num_points} points")
    return labels


def write_point_labels(path: PathLike, semantic: np.ndarray, instance: np.ndarray | None = None) -> None:
    semantic = np.asarray(semantic, dtype=np.uint32)
    if semantic.max(initial=0) > 0xFFFF:
        raise DataFormatError(f"{path}: semantic ids must fit in 16 bits")
    inst = np.zeros_like(semantic) if instance is None else np.asarray(instance, dtype=np.uint32)
    write_bytes(path, (semantic | (inst << 16)).astype(np.uint32).tobytes())


def pack_bits(grid: np.ndarray) -> bytes:
    """Bit-pack a bool grid (x outermost, z fastest), MSB first as SemanticKITTI does."""
    return np.packbits(np.asarray(grid, dtype=bool).reshape(-1)).tobytes()


def unpack_bits(data: bytes, shape: tuple[int, int, int]) -> np.ndarray:
    return np.unpackbits(np.frombuffer(data, dtype=np.uint8))[: int(np.prod(shape))].astype(bool).reshape(shape)


def read_voxel_bits(path: PathLike, shape: tuple[int, int, int]) -> np.ndarray:
    """bool [X, Y, Z] from a bit-packed `.bin`, `.invalid` or `.occluded` file."""
    path = Path(path)
    if not path.is_file():
        raise DataFormatError(f"{path}: no such voxel file")
    data = path.read_bytes()
    expected = (int(np.prod(shape)) + 7) // 8
    if len(data) != expected:
        raise DataFormatError(f"{path}: {len(data)} bytes, expected {expected} for a bit-packed {shape} grid")
    return unpack_bits(data, shape)


def write_voxel_bits(path: PathLike, grid: np.ndarray) -> None:
    write_bytes(path, pack_bits(grid))


def read_voxel_labels(path: PathLike, shape: tuple[int, int, int]) -> np.ndarray:
    """uint16 [X, Y, Z] raw ids from a voxel `.label` file."""
    labels = _read(path, np.uint16, "voxel label")
    if labels.size != int(np.prod(shape)):
        raise DataFormatError(f"{path}: {labels.size} voxel labels, expected {int(np.prod(shape))} for {shape}")
    return labels.reshape(shape)


def write_voxel_labels(path: PathLike, labels: np.ndarray) -> None:
    write_bytes(path, np.asarray(labels, dtype=np.uint16).tobytes())


def _read_text_rows(path: PathLike, what: str) -> list[str]:
    path = Path(path)
    if not path.is_file():
        raise DataFormatError(f"{path}: no such {what} file")
    return [line for line in path.read_text().splitlines() if line.strip()]


def read_poses(path: PathLike) -> np.ndarray:
    """float64 [N, 4, 4] poses (camera frame of frame 0, KITTI convention)."""
    rows = _read_text_rows(path, "poses")
    poses = np.tile(np.eye(4), (len(rows), 1, 1))
    for i, row in enumerate(rows):
        values = row.split()
        if len(values) != 12:
            raise DataFormatError(f"{path}:{i + 1}: a pose row has 12 numbers (3x4), got {len(values)}")
        poses[i, :3, :4] = np.array(values, dtype=np.float64).reshape(3, 4)
    return poses


def write_poses(path: PathLike, poses: np.ndarray) -> None:
    poses = np.asarray(poses, dtype=np.float64)
    write_text(path, "".join(" ".join(f"{v:.9e}" for v in p[:3, :4].reshape(-1)) + "\n" for p in poses))


def read_calib(path: PathLike) -> dict[str, np.ndarray]:
    """Calibration matrices as 4x4 float64, keyed as in the file (P0..P3, Tr = velodyne -> camera)."""
    calib: dict[str, np.ndarray] = {}
    for i, row in enumerate(_read_text_rows(path, "calib")):
        key, _, values = row.partition(":")
        numbers = values.split()
        if len(numbers) != 12:
            raise DataFormatError(f"{path}:{i + 1}: {key!r} has {len(numbers)} numbers, expected 12 (3x4)")
        mat = np.eye(4)
        mat[:3, :4] = np.array(numbers, dtype=np.float64).reshape(3, 4)
        calib[key.strip()] = mat
    return calib


# KITTI's nominal velodyne -> camera rotation (x forward, y left, z up -> z forward, x right, y down)
NOMINAL_TR_VELO_TO_CAM = np.array([[0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [1.0, 0.0, 0.0, 0.0],
                                   [0.0, 0.0, 0.0, 1.0]])


def velo_to_cam(calib: dict[str, np.ndarray], source: PathLike = "calib.txt") -> np.ndarray:
    """`Tr` of a calibration, or the nominal KITTI axis permutation (with a warning) where it is absent.

    Some KITTI odometry downloads ship calib.txt with P0..P3 only; poses are then exact up to the
    lever arm between camera and velodyne (about 0.3 m).
    """
    if "Tr" in calib:
        return calib["Tr"]
    warnings.warn(f"{source}: no 'Tr' (velodyne -> camera) entry; using KITTI's nominal axis permutation",
                  stacklevel=2)
    return NOMINAL_TR_VELO_TO_CAM.copy()


def write_calib(path: PathLike, calib: dict[str, np.ndarray]) -> None:
    write_text(path, "".join(
        f"{key}: " + " ".join(f"{v:.12e}" for v in np.asarray(mat)[:3, :4].reshape(-1)) + "\n"
        for key, mat in calib.items()
    ))


def read_times(path: PathLike) -> np.ndarray:
    """float64 [N] timestamps in seconds from the sequence start."""
    rows = _read_text_rows(path, "times")
    try:
        return np.array([float(r) for r in rows], dtype=np.float64)
    except ValueError as exc:
        raise DataFormatError(f"{path}: times are one number per line ({exc})") from None


def write_times(path: PathLike, times: np.ndarray) -> None:
    write_text(path, "".join(f"{t:.6e}\n" for t in np.asarray(times, dtype=np.float64)))


def velodyne_poses(poses_cam: np.ndarray, tr_velo_to_cam: np.ndarray) -> np.ndarray:
    """Poses of the velodyne in the frame of the first velodyne: inv(Tr) @ P @ Tr, [N, 4, 4]."""
    return np.linalg.inv(tr_velo_to_cam) @ poses_cam @ tr_velo_to_cam
