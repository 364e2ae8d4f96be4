"""Analytic solids of a synthetic scene: yaw-rotated boxes, vertical cylinders and ellipsoids.

All lengths are metres in the world frame (z up, ground at z = 0). A primitive's `size` is its
half extents (box), (radius, radius, half height) (cylinder) or its three radii (ellipsoid),
in its own frame, which is the world frame rotated by `yaw` about z around `center`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BOX, CYLINDER, ELLIPSOID = 0, 1, 2


@dataclass
class Primitives:
    """P solids. kind int8 [P]; center, size float64 [P, 3]; yaw float64 [P] (rad);
    label uint16 [P] raw semantic id; instance uint16 [P] (0 = stuff); albedo float32 [P] in 0..1;
    porosity float32 [P]: probability that a beam passes through (foliage)."""

    kind: np.ndarray
    center: np.ndarray
    size: np.ndarray
    yaw: np.ndarray
    label: np.ndarray
    instance: np.ndarray
    albedo: np.ndarray
    porosity: np.ndarray

    def __len__(self) -> int:
        return len(self.kind)

    @staticmethod
    def concat(parts: list[Primitives]) -> Primitives:
        parts = [p for p in parts if len(p)] or [empty()]
        return Primitives(*(np.concatenate([getattr(p, f) for p in parts]) for f in _FIELDS))

    @property
    def radius(self) -> np.ndarray:
        """float64 [P]: radius of a bounding sphere about each centre."""
        r = np.linalg.norm(self.size, axis=1)
        return np.where(self.kind == ELLIPSOID, self.size.max(axis=1), r)

    def world_aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounds float64 [P, 3] (min, max) in the world frame."""
        c, s = np.abs(np.cos(self.yaw)), np.abs(np.sin(self.yaw))
        hx = np.where(self.kind == BOX, c * self.size[:, 0] + s * self.size[:, 1], self.size[:, :2].max(axis=1))
        hy = np.where(self.kind == BOX, s * self.size[:, 0] + c * self.size[:, 1], self.size[:, :2].max(axis=1))
        half = np.stack([hx, hy, self.size[:, 2]], axis=1)
        return self.center - half, self.center + half


_FIELDS = ("kind", "center", "size", "yaw", "label", "instance", "albedo", "porosity")


def empty() -> Primitives:
    return Primitives(np.zeros(0, np.int8), np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0),
                      np.zeros(0, np.uint16), np.zeros(0, np.uint16), np.zeros(0, np.float32),
                      np.zeros(0, np.float32))


class PrimitiveList:
    """Collects primitives one by one while a scene is generated; `build()` gives the arrays."""

    def __init__(self) -> None:
        self._rows: list[tuple] = []

    def add(self, kind: int, center: tuple[float, float, float] | np.ndarray, size: tuple[float, float, float],
            yaw: float, label: int, albedo: float, instance: int = 0, porosity: float = 0.0) -> None:
        self._rows.append((kind, tuple(np.asarray(center, dtype=np.float64)), tuple(size), yaw, label, instance,
                           albedo, porosity))

    def build(self) -> Primitives:
        if not self._rows:
            return empty()
        kind, center, size, yaw, label, inst, albedo, por = zip(*self._rows, strict=True)
        return Primitives(np.array(kind, np.int8), np.array(center, np.float64), np.array(size, np.float64),
                          np.array(yaw, np.float64), np.array(label, np.uint16), np.array(inst, np.uint16),
                          np.array(albedo, np.float32), np.array(por, np.float32))


def to_local(points: np.ndarray, center: np.ndarray, yaw: float) -> np.ndarray:
    """World points [N, 3] -> the primitive frame (centre at 0, rotated by -yaw)."""
    c, s = np.cos(yaw), np.sin(yaw)
    d = points - center
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]], axis=1)


def rotate_dirs(dirs: np.ndarray, yaw: float) -> np.ndarray:
    """Directions [N, 3] rotated by -yaw about z (into a primitive frame)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([c * dirs[:, 0] + s * dirs[:, 1], -s * dirs[:, 0] + c * dirs[:, 1], dirs[:, 2]], axis=1)


def inside(kind: int, size: np.ndarray, local: np.ndarray) -> np.ndarray:
    """bool [N]: local points [N, 3] inside a solid of this kind and size (boundary included)."""
    if kind == BOX:
        return (np.abs(local) <= size).all(axis=1)
    if kind == CYLINDER:
        return (local[:, 0] ** 2 + local[:, 1] ** 2 <= size[0] ** 2) & (np.abs(local[:, 2]) <= size[2])
    return ((local / size) ** 2).sum(axis=1) <= 1.0
