"""A spinning multi-beam LiDAR, ray-cast against a scene with numpy.

Rays form a [beams, columns] grid in the sensor frame (x forward, y left, z up): beam elevations
from top to bottom, azimuth from 0 (forward) counter-clockwise, which is also the order of the
points in the written scan (ring by ring, as in KITTI). Each primitive is tested only against
the block of rays its bounding sphere can reach.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olsd_ros.synth.intersect import ellipsoid_chord, intersect
from olsd_ros.synth.primitives import ELLIPSOID, rotate_dirs
from olsd_ros.synth.scene import Scene

GROUND = -1  # hit id of the ground


@dataclass(frozen=True)
class LidarConfig:
    """elevations: beam elevation angles (deg), top first; columns: azimuth steps per turn;
    ranges in m; noise: range noise std (m); dropout: base probability a return is lost."""

    elevations: tuple[float, ...]
    columns: int
    min_range: float
    max_range: float
    noise: float
    dropout: float

    def directions(self) -> np.ndarray:
        """Unit ray directions float64 [beams * columns, 3] in the sensor frame, beam-major."""
        el = np.radians(np.asarray(self.elevations))[:, None]
        az = 2.0 * np.pi * np.arange(self.columns)[None, :] / self.columns
        d = np.stack(np.broadcast_arrays(np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)), axis=-1)
        return d.reshape(-1, 3)


def hdl64e(columns: int = 2083) -> LidarConfig:
    """HDL-64E-like: 32 upper beams +2..-8.33 deg, 32 lower beams -8.83..-24.9 deg, ~0.17 deg azimuth."""
    upper = np.linspace(2.0, -8.33, 32)
    lower = np.linspace(-8.83, -24.9, 32)
    return LidarConfig(tuple(np.r_[upper, lower].round(4)), columns, 2.5, 80.0, 0.02, 0.03)


def indoor_lidar(beams: int = 32, fov: float = 15.0, columns: int = 1024) -> LidarConfig:
    """A 32-beam, +-15 deg sensor with 1 cm range noise, for rooms."""
    return LidarConfig(tuple(np.linspace(fov, -fov, beams).round(4)), columns, 0.3, 30.0, 0.01, 0.01)


def ring32(columns: int = 2000) -> LidarConfig:
    """A 32-ring spinning sensor like the real driver message in ../shared/data/pointcloud2_real (its rings'
    median elevations: +14.8 deg at ring 0 to -12.8 deg at ring 28, about 0.98 deg apart; 2000 columns;
    93% of the rays return): +14.8..-15.7 deg, 2000 columns, 0.3-120 m, 1.5 cm noise."""
    return LidarConfig(tuple(np.linspace(14.8, -15.7, 32).round(4)), columns, 0.3, 120.0, 0.015, 0.04)


SENSORS = {"hdl64e": hdl64e, "ring32": ring32, "indoor32": indoor_lidar}
"""`olsd synth --sensor` names: the HDL-64E of KITTI, a 32-ring sensor like the real driver message, the
indoor preset's 32-beam sensor."""


@dataclass
class Scan:
    """points float32 [N, 4] (x, y, z in the sensor frame, m; intensity 0..1); label uint16 [N]
    raw ids; instance uint16 [N]."""

    points: np.ndarray
    label: np.ndarray
    instance: np.ndarray


def _ray_block(cfg: LidarConfig, center_s: np.ndarray, radius: float) -> np.ndarray:
    """Indices of the rays that can meet a sphere (centre in the sensor frame, radius in m)."""
    dist = float(np.linalg.norm(center_s))
    n_b, n_c = len(cfg.elevations), cfg.columns
    if dist <= radius * 1.05 + 0.05:
        return np.arange(n_b * n_c)
    half = np.arcsin(min(1.0, radius / dist)) + 1e-3
    az = np.arctan2(center_s[1], center_s[0])
    el = np.arcsin(center_s[2] / dist)
    c0 = int(np.floor((az - half) * n_c / (2 * np.pi)))
    c1 = int(np.ceil((az + half) * n_c / (2 * np.pi)))
    cols = np.arange(c0, c1 + 1) % n_c
    elev = np.radians(np.asarray(cfg.elevations))
    rows = np.nonzero((elev >= el - half) & (elev <= el + half))[0]
    return (rows[:, None] * n_c + cols[None, :]).reshape(-1)


def cast(scene: Scene, t: float, cfg: LidarConfig, rng: np.random.Generator) -> Scan:
    """Simulate one sweep at time t (s): nearest hits, range noise, dropout, intensity."""
    pose = scene.sensor_pose(t)
    rot, origin = pose[:3, :3], pose[:3, 3]
    dirs_s = cfg.directions()
    dirs = dirs_s @ rot.T
    best_t, normal = scene.ground.raycast(origin, dirs)
    best_id = np.full(len(dirs), GROUND, dtype=np.int64)
    solids = scene.solids(t)
    reach = np.linalg.norm(solids.center - origin, axis=1) - solids.radius < cfg.max_range
    for p in np.nonzero(reach)[0]:
        rays = _ray_block(cfg, rot.T @ (solids.center[p] - origin), float(solids.radius[p]))
        if not len(rays):
            continue
        kind, yaw, size = int(solids.kind[p]), float(solids.yaw[p]), solids.size[p]
        o_l = rotate_dirs((origin - solids.center[p])[None], yaw)[0]
        d_l = rotate_dirs(dirs[rays], yaw)
        tp, n_l = intersect(kind, o_l, d_l, size)
        if solids.porosity[p] > 0:  # foliage: some beams pass, the rest stop somewhere inside
            passes = rng.random(len(tp)) < solids.porosity[p]
            tp = np.where(passes, np.inf, tp)
            if kind == ELLIPSOID:
                depth = np.minimum(ellipsoid_chord(o_l, d_l, size), 0.4) * rng.random(len(tp)) ** 3
                tp = tp + np.where(np.isfinite(tp), depth, 0.0)
        closer = tp < best_t[rays]
        if closer.any():
            idx = rays[closer]
            best_t[idx] = tp[closer]
            best_id[idx] = p
            c, s = np.cos(yaw), np.sin(yaw)
            nl = n_l[closer]
            normal[idx] = np.stack([c * nl[:, 0] - s * nl[:, 1], s * nl[:, 0] + c * nl[:, 1], nl[:, 2]], axis=1)
    rng_m = best_t + rng.normal(0.0, cfg.noise, len(best_t))
    hit_xy = origin[:2] + np.where(np.isfinite(best_t), best_t, 0.0)[:, None] * dirs[:, :2]
    is_ground = best_id == GROUND
    safe = np.where(is_ground, 0, best_id)
    albedo = np.where(is_ground, scene.ground.albedo_at(hit_xy), solids.albedo[safe])
    label = np.where(is_ground, scene.ground.label_at(hit_xy), solids.label[safe]).astype(np.uint16)
    instance = np.where(is_ground, 0, solids.instance[safe]).astype(np.uint16)
    cos_inc = np.abs((normal * dirs).sum(axis=1))
    intensity = albedo * (0.7 + 0.3 * cos_inc) * np.exp(rng.normal(0.0, 0.15, len(dirs)))
    frac = np.clip(best_t / cfg.max_range, 0.0, 1.0)
    p_drop = cfg.dropout + 0.6 * frac**3 * (1.0 - np.clip(albedo, 0.0, 1.0))
    keep = (np.isfinite(best_t) & (rng_m >= cfg.min_range) & (rng_m <= cfg.max_range)
            & (rng.random(len(dirs)) >= p_drop))
    xyz = dirs_s[keep] * rng_m[keep, None]
    inten = np.round(np.clip(intensity[keep], 0.0, 0.99), 2)
    points = np.concatenate([xyz, inten[:, None]], axis=1).astype(np.float32)
    return Scan(points, label[keep], instance[keep])
