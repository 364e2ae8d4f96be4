"""Rigid transforms as float64 [4, 4] matrices: quaternion conversions, interpolation and static offsets,
all through scipy.spatial.transform."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp


def matrix_to_quaternion(matrix: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w), w >= 0, of the rotation of a [4, 4] or [3, 3] matrix (scipy, nearest rotation
    for a slightly non-orthogonal one)."""
    q = Rotation.from_matrix(np.asarray(matrix, dtype=np.float64)[:3, :3]).as_quat()
    return q if q[3] >= 0 else -q


def quaternion_to_matrix(translation: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
    """[4, 4] transform from a translation (x, y, z) in m and a quaternion (x, y, z, w), normalised by scipy."""
    out = np.eye(4)
    out[:3, :3] = Rotation.from_quat(np.asarray(quaternion, dtype=np.float64)).as_matrix()
    out[:3, 3] = translation
    return out


def interpolate_pose(p0: np.ndarray, p1: np.ndarray, w: float) -> np.ndarray:
    """[4, 4] pose a share `w` in [0, 1] of the way from p0 to p1: linear translation, slerp rotation."""
    rot = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([p0[:3, :3], p1[:3, :3]])))([w]).as_matrix()[0]
    out = np.eye(4)
    out[:3, :3] = rot
    out[:3, 3] = (1 - w) * np.asarray(p0)[:3, 3] + w * np.asarray(p1)[:3, 3]
    return out


def offset_matrix(xyz_rpy: tuple[float, ...]) -> np.ndarray:
    """[4, 4] of (x, y, z in m, roll, pitch, yaw in rad), fixed-axis roll-pitch-yaw as a static TF gives it."""
    out = np.eye(4)
    out[:3, :3] = Rotation.from_euler("xyz", xyz_rpy[3:]).as_matrix()
    out[:3, 3] = xyz_rpy[:3]
    return out
