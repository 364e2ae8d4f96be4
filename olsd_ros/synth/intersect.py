"""Ray / solid intersections in a primitive's own frame, vectorized over rays sharing one origin.

Each function takes the ray origin o [3] and unit directions d [N, 3] in the primitive frame and
returns the entry distance t [N] (m, +inf on a miss or when the origin is inside) and the outward
unit normal [N, 3] at the entry point (also in the primitive frame).
"""

from __future__ import annotations

import numpy as np

from olsd_ros.synth.primitives import BOX, CYLINDER

EPS = 1e-6


def box(o: np.ndarray, d: np.ndarray, half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Slab test against the box [-half, half]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        t1, t2 = (-half - o) * inv, (half - o) * inv
    near = np.nan_to_num(np.minimum(t1, t2), nan=-np.inf)
    far = np.nan_to_num(np.maximum(t1, t2), nan=np.inf)
    axis = near.argmax(axis=1)
    t_near = near[np.arange(len(d)), axis]
    t_far = far.min(axis=1)
    hit = (t_near <= t_far) & (t_near > EPS)
    normal = np.zeros_like(d)
    normal[np.arange(len(d)), axis] = -np.sign(d[np.arange(len(d)), axis])
    return np.where(hit, t_near, np.inf), normal


def cylinder(o: np.ndarray, d: np.ndarray, size: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertical cylinder of radius size[0] and half height size[2], with caps."""
    r, hz = size[0], size[2]
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = 2.0 * (o[0] * d[:, 0] + o[1] * d[:, 1])
    c = o[0] ** 2 + o[1] ** 2 - r * r
    disc = b * b - 4.0 * a * c
    with np.errstate(divide="ignore", invalid="ignore"):
        t_side = (-b - np.sqrt(np.maximum(disc, 0.0))) / (2.0 * a)
        z_side = o[2] + t_side * d[:, 2]
        side_ok = (disc >= 0) & (a > EPS) & (t_side > EPS) & (np.abs(z_side) <= hz)
        cap_z = np.where(d[:, 2] < 0, hz, -hz)
        t_cap = (cap_z - o[2]) / d[:, 2]
        px, py = o[0] + t_cap * d[:, 0], o[1] + t_cap * d[:, 1]
        cap_ok = (t_cap > EPS) & (px * px + py * py <= r * r) & (np.abs(o[2]) > hz)
    t_side = np.where(side_ok, t_side, np.inf)
    t_cap = np.where(cap_ok, t_cap, np.inf)
    use_cap = t_cap < t_side
    t = np.minimum(t_side, t_cap)
    p = o + np.where(np.isfinite(t), t, 0.0)[:, None] * d
    normal = np.stack([p[:, 0], p[:, 1], np.zeros(len(d))], axis=1) / max(r, EPS)
    normal[use_cap] = np.stack([np.zeros(use_cap.sum()), np.zeros(use_cap.sum()), np.sign(cap_z[use_cap])], axis=1)
    return t, normal


def ellipsoid(o: np.ndarray, d: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned ellipsoid with the given radii (a unit sphere after scaling)."""
    os_, ds = o / radii, d / radii
    a = (ds * ds).sum(axis=1)
    b = 2.0 * ds @ os_
    c = float(os_ @ os_) - 1.0
    disc = b * b - 4.0 * a * c
    t = (-b - np.sqrt(np.maximum(disc, 0.0))) / (2.0 * a)
    ok = (disc >= 0) & (t > EPS) & (c > 0)
    t = np.where(ok, t, np.inf)
    p = o + np.where(ok, t, 0.0)[:, None] * d
    normal = p / radii**2
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), EPS)
    return t, normal


def intersect(kind: int, o: np.ndarray, d: np.ndarray, size: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if kind == BOX:
        return box(o, d, size)
    if kind == CYLINDER:
        return cylinder(o, d, size)
    return ellipsoid(o, d, size)


def ellipsoid_chord(o: np.ndarray, d: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Length (m) of each ray inside the ellipsoid (0 on a miss); unit d [N, 3]."""
    os_, ds = o / radii, d / radii
    a = (ds * ds).sum(axis=1)
    b = 2.0 * ds @ os_
    c = float(os_ @ os_) - 1.0
    return np.sqrt(np.maximum(b * b - 4.0 * a * c, 0.0)) / a
