"""A spinning multi-beam LiDAR, ray-cast against a scene with numpy.

Rays form a [beams, columns] grid in the sensor frame (x forward, y left, z up): beam elevations
from top to bottom, azimuth from 0 (forward) counter-clockwise, which is also the order of the
points in the written scan (ring by ring, as in KITTI). Each primitive is tested only against
the block of rays its bounding sphere can reach. Missing returns: a base dropout plus a far-and-dark term
(`hdl64e`, `ring32`, `indoor32`, kept as they are for the data sets made with them), or a `ReturnModel` with
the ego car's body, a roof-rack shadow, and range, dark and glancing surfaces (`hdl64e_kitti`; `ring32_measured`
has none of these: its base dropout alone).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olsd_ros.synth.intersect import ellipsoid_chord, intersect
from olsd_ros.synth.primitives import ELLIPSOID, rotate_dirs
from olsd_ros.synth.scene import Scene

GROUND = -1  # hit id of the ground


@dataclass(frozen=True)
class EgoBody:
    """The ego car under a roof sensor, as the footprint it casts on the horizontal plane `drop` m below the
    sensor (its hood and boot): a superellipse |x / length|^exponent + |y / half width|^exponent <= 1, `front` m
    long ahead of the sensor and `half_front` m half-wide there, `back` and `half_back` behind it. A downward ray
    that crosses that plane inside the footprint before its hit returns nothing (the body takes it)."""

    drop: float
    front: float
    back: float
    half_front: float
    half_back: float
    exponent: float = 4.0

    def blocks(self, dirs: np.ndarray, hit_t: np.ndarray | None = None) -> np.ndarray:
        """bool [R]: the rays (unit directions float [R, 3] in the sensor frame) the body hides; with `hit_t`
        float [R] (m, inf = no hit) only those whose hit lies beyond the footprint's plane."""
        down = -dirs[:, 2]
        t = self.drop / np.maximum(down, 1e-9)  # distance (m) to the plane along the ray
        x, y = t * dirs[:, 0], t * dirs[:, 1]
        ahead = x >= 0
        length = np.where(ahead, self.front, self.back)
        half = np.where(ahead, self.half_front, self.half_back)
        inside = (np.abs(x) / length) ** self.exponent + (np.abs(y) / half) ** self.exponent <= 1.0
        out = (down > 0) & inside
        return out if hit_t is None else out & (t < hit_t)


@dataclass(frozen=True)
class ReturnModel:
    """Structured missing returns, on top of the base `LidarConfig.dropout`, per ray of range r (m) on a surface
    of albedo a (0..1) hit at incidence cosine c (0..1, 1 = head-on):

    - far: weak echoes, `far` * (r / max_range)^3 * (1 - a * c): rising with range, more on dark and glancing
      surfaces;
    - dark: glossy dark paint and glass seen obliquely, `dark` * clip(1 - a / dark_albedo, 0, 1) * (1 - c);
    - body: the rays the ego car hides (`EgoBody`), or None;
    - shadow: (beam, from, to) azimuth sectors (deg, counter-clockwise from forward, from <= az < to) that a
      beam never sees through (fixtures on the roof beside the sensor).

    A ray returns with probability (1 - dropout)(1 - far)(1 - dark), never behind the body or in a shadow."""

    far: float
    dark: float
    dark_albedo: float
    body: EgoBody | None = None
    shadow: tuple[tuple[int, float, float], ...] = ()

    def hidden(self, cfg: LidarConfig, dirs: np.ndarray, hit_t: np.ndarray | None = None) -> np.ndarray:
        """bool [R]: the rays of a beam-major sweep of `cfg` (dirs float [R, 3], sensor frame) that the body or
        the shadow take; with `hit_t` (m) the body takes only the rays whose hit lies beyond it."""
        out = np.zeros(len(dirs), bool) if self.body is None else self.body.blocks(dirs, hit_t)
        if not self.shadow:
            return out
        az = 360.0 * np.arange(cfg.columns) / cfg.columns  # deg, of each column
        grid = out.reshape(len(cfg.elevations), cfg.columns).copy()
        for beam, lo, hi in self.shadow:
            grid[beam] |= (az >= lo) & (az < hi)
        return grid.reshape(-1)

    def drop_probability(self, cfg: LidarConfig, dirs: np.ndarray, hit_t: np.ndarray, albedo: np.ndarray,
                         cos_inc: np.ndarray) -> np.ndarray:
        """float [R]: the probability that each ray of a beam-major sweep of `cfg` returns nothing; dirs float
        [R, 3] (sensor frame), hit_t float [R] (m, inf = no hit), albedo and cos_inc float [R] (0..1)."""
        a, c = np.clip(albedo, 0.0, 1.0), np.clip(cos_inc, 0.0, 1.0)
        frac = np.clip(hit_t / cfg.max_range, 0.0, 1.0)
        keep = (1.0 - cfg.dropout) * (1.0 - self.far * frac**3 * (1.0 - a * c))
        keep = keep * (1.0 - self.dark * np.clip(1.0 - a / self.dark_albedo, 0.0, 1.0) * (1.0 - c))
        return np.where(self.hidden(cfg, dirs, hit_t), 1.0, 1.0 - keep)


@dataclass(frozen=True)
class LidarConfig:
    """elevations: beam elevation angles (deg), top first; columns: azimuth steps per turn;
    ranges in m; noise: range noise std (m); dropout: base probability a return is lost;
    returns: structured missing returns (None: the base dropout plus a far-and-dark term)."""

    elevations: tuple[float, ...]
    columns: int
    min_range: float
    max_range: float
    noise: float
    dropout: float
    returns: ReturnModel | None = None

    def directions(self) -> np.ndarray:
        """Unit ray directions float64 [beams * columns, 3] in the sensor frame, beam-major."""
        el = np.radians(np.asarray(self.elevations))[:, None]
        az = 2.0 * np.pi * np.arange(self.columns)[None, :] / self.columns
        d = np.stack(np.broadcast_arrays(np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)), axis=-1)
        return d.reshape(-1, 3)


# KITTI's HDL-64E, measured from the 10 real SemanticKITTI scans of ../shared/data/semantickitti_mini/sequences/00
# by olsd_ros.bench.sim_real.measure_hdl64e; re-derive (prints this block, after a per-beam listing) with
#   olsd sim-vs-real --real ../shared/data/semantickitti_mini/sequences/00 --beam-table
# Rings come from the scan order (a KITTI .bin holds the points ring by ring, each ring one turn from forward).
# ELEVATIONS: deg, top first, each ring's median elevation over its points in all 10 scans (the per-laser offsets
# spread a ring's elevations by 0.3-0.8 deg interquartile). Two blocks: +2.6..-7.8 deg about 0.34 deg apart and
# -8.4..-23.7 deg about 0.49 deg apart (the old table: +2.0..-8.33 and -8.83..-24.9 deg, evenly spaced).
# TURN_RETURNED: each ring's share of its turn that returned (1 - the missing rays in the azimuth gaps between its
# points, in units of the ring's median step); not used in the simulation but the check of the next two: what the
# body and the shadow leave of each lower beam's loss is within 3 points (the listing's residual).
# EGO_BODY (m): the car's footprint fitted to the lower beams' gaps in the plane 0.73 m below the sensor (1.0 m
# above the road). RACK_SHADOW: (beam, from, to) azimuth runs (deg, counter-clockwise from forward) of at least
# 2 deg where a lower beam returned nothing in >= 80% of the scans outside that footprint: the roof rack's posts
# behind the sensor (157-166 and 197-207 deg), a mount on the right a little ahead (280-305 deg) and the car's
# corners under the lowest beams.
KITTI_HDL64E_ELEVATIONS = (
    2.629, 2.264, 2.013, 1.567, 1.280, 0.868, 0.596, 0.215, -0.126, -0.540,
    -0.839, -1.183, -1.546, -1.868, -2.178, -2.527, -2.835, -3.232, -3.513, -3.901,
    -4.202, -4.560, -4.876, -5.177, -5.551, -5.859, -6.156, -6.434, -6.798, -7.155,
    -7.383, -7.765, -8.387, -8.902, -9.359, -9.755, -10.216, -10.813, -11.306, -11.735,
    -12.188, -12.611, -13.147, -13.659, -14.235, -14.674, -15.165, -15.537, -16.163, -16.682,
    -17.251, -17.718, -18.213, -18.638, -19.076, -19.631, -20.134, -20.786, -21.266, -21.695,
    -22.127, -22.751, -23.215, -23.741,
)
KITTI_HDL64E_TURN_RETURNED = (
    0.916, 0.910, 0.897, 0.906, 0.897, 0.904, 0.906, 0.906, 0.906, 0.911,
    0.926, 0.934, 0.942, 0.945, 0.952, 0.956, 0.966, 0.963, 0.979, 0.954,
    0.972, 0.938, 0.959, 0.967, 0.920, 0.938, 0.951, 0.918, 0.925, 0.907,
    0.939, 0.938, 0.977, 0.970, 0.980, 0.953, 0.943, 0.971, 0.988, 0.967,
    0.970, 0.971, 0.904, 0.922, 0.902, 0.907, 0.928, 0.907, 0.888, 0.899,
    0.899, 0.885, 0.830, 0.798, 0.796, 0.790, 0.763, 0.695, 0.659, 0.647,
    0.611, 0.582, 0.565, 0.520,
)
KITTI_EGO_BODY = EgoBody(drop=0.73, front=1.94, back=2.26, half_front=0.65, half_back=0.95, exponent=4.0)
KITTI_RACK_SHADOW = (
    (42, 159, 166), (42, 200, 207), (43, 156, 164), (43, 197, 205), (44, 158, 166), (44, 199, 208), (45, 156, 164),
    (45, 196, 205), (46, 159, 165), (46, 200, 207), (47, 157, 162), (47, 198, 203), (47, 288, 296), (48, 161, 166),
    (48, 200, 205), (48, 286, 303), (49, 159, 164), (49, 197, 202), (49, 282, 299), (50, 162, 166), (50, 199, 204),
    (50, 285, 304), (51, 160, 164), (51, 197, 201), (51, 279, 300), (52, 199, 203), (52, 284, 304), (53, 200, 202),
    (53, 279, 299), (54, 201, 206), (54, 285, 306), (55, 130, 132), (55, 281, 301), (56, 133, 138), (56, 205, 207),
    (56, 234, 239), (56, 285, 305), (57, 128, 135), (57, 229, 236), (57, 281, 299), (58, 131, 135), (58, 137, 139),
    (58, 232, 240), (58, 285, 304), (59, 127, 136), (59, 228, 237), (59, 280, 296), (60, 132, 141), (60, 210, 212),
    (60, 233, 241), (60, 286, 299), (60, 325, 327), (60, 332, 335), (61, 26, 30), (61, 35, 38), (61, 128, 135),
    (61, 140, 143), (61, 222, 224), (61, 229, 238), (61, 282, 292), (61, 322, 326), (61, 329, 332), (62, 29, 33),
    (62, 36, 41), (62, 132, 135), (62, 138, 140), (62, 143, 148), (62, 212, 214), (62, 225, 228), (62, 232, 239),
    (62, 287, 294), (62, 324, 327), (62, 331, 335), (63, 26, 30), (63, 32, 38), (63, 128, 139), (63, 140, 145),
    (63, 219, 225), (63, 227, 237), (63, 281, 286), (63, 323, 325), (63, 327, 332),
)


def hdl64e(columns: int = 2083) -> LidarConfig:
    """HDL-64E-like: 32 upper beams +2..-8.33 deg, 32 lower beams -8.83..-24.9 deg, ~0.17 deg azimuth."""
    upper = np.linspace(2.0, -8.33, 32)
    lower = np.linspace(-8.83, -24.9, 32)
    return LidarConfig(tuple(np.r_[upper, lower].round(4)), columns, 2.5, 80.0, 0.02, 0.03)


def hdl64e_kitti(columns: int = 2083) -> LidarConfig:
    """KITTI's own HDL-64E: the measured beam table, and missing returns structured like the real ones (the car's
    body and the roof rack's shadow under the lower beams; dark and glancing surfaces, range; a 0.5% base
    dropout); 2083 columns (~0.17 deg), 2.5-80 m, 2 cm range noise."""
    returns = ReturnModel(far=0.35, dark=1.0, dark_albedo=0.15, body=KITTI_EGO_BODY, shadow=KITTI_RACK_SHADOW)
    return LidarConfig(KITTI_HDL64E_ELEVATIONS, columns, 2.5, 80.0, 0.02, 0.005, returns)


def indoor_lidar(beams: int = 32, fov: float = 15.0, columns: int = 1024) -> LidarConfig:
    """A 32-beam, +-15 deg sensor with 1 cm range noise, for rooms."""
    return LidarConfig(tuple(np.linspace(fov, -fov, beams).round(4)), columns, 0.3, 30.0, 0.01, 0.01)


def ring32(columns: int = 2000) -> LidarConfig:
    """A 32-ring spinning sensor like the real driver message in ../shared/data/pointcloud2_real (its rings'
    median elevations: +14.8 deg at ring 0 to -12.8 deg at ring 28, about 0.98 deg apart; 2000 columns;
    93% of the rays return): +14.8..-15.7 deg, 2000 columns, 0.3-120 m, 1.5 cm noise."""
    return LidarConfig(tuple(np.linspace(14.8, -15.7, 32).round(4)), columns, 0.3, 120.0, 0.015, 0.04)


# The 32-ring sensor of the real driver message in ../shared/data/pointcloud2_real, measured by
# olsd_ros.bench.ring_sensor; re-derive with
#   olsd sim-vs-real --cloud ../shared/data/pointcloud2_real/dds_message.bin --ring-table
# The message holds 1000 azimuths (0.36 deg) x 2 echoes x 32 rings; a ray with one echo is written twice, so a ray
# counts once. ELEVATIONS: deg, top first, each ring's median elevation (about 0.98 deg apart, the lowest two 0.9).
# Its missing rays lie in runs (6.9% of the rays, median run 10 rays: upper rings towards open sky); lone misses
# between two returns are 0.32% of the rays: the dropout.
RING32_ELEVATIONS = (
    14.786, 13.784, 12.783, 11.791, 10.789, 9.797, 8.814, 7.822, 6.761, 5.791,
    4.811, 3.851, 2.905, 1.928, 0.949, -0.010, -0.989, -1.979, -2.940, -3.919,
    -4.885, -5.865, -6.843, -7.813, -8.814, -9.795, -10.786, -11.777, -12.767, -13.754,
    -14.610, -15.596,
)
NO_STRUCTURED_LOSS = ReturnModel(far=0.0, dark=0.0, dark_albedo=1.0)


def ring32_measured(columns: int = 1000) -> LidarConfig:
    """The real driver message's 32-ring sensor as measured: its beam table, 1000 columns (0.36 deg), the nearest
    and farthest returns of the message (0.07-125 m), 0.32% dropout and no other loss than rays that meet
    nothing in range (the message's misses run together: none of its rays is lost ray by ray beyond that);
    1.5 cm range noise (not measurable from one message)."""
    return LidarConfig(RING32_ELEVATIONS, columns, 0.07, 125.0, 0.015, 0.0032, NO_STRUCTURED_LOSS)


SENSORS = {"hdl64e": hdl64e, "hdl64e_kitti": hdl64e_kitti, "ring32": ring32, "ring32_measured": ring32_measured,
           "indoor32": indoor_lidar}
"""`olsd synth --sensor` names: the HDL-64E-like sensor the kitti preset uses (evenly spaced beams, uniform
dropout), KITTI's HDL-64E as measured from the real sample, a 32-ring sensor like the real driver message (evenly
spaced beams, 4% dropout), the same sensor as measured from that message, the indoor preset's 32-beam sensor."""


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
    if cfg.returns is None:  # the original sensors' dropout: keep it exactly, their data sets depend on it
        frac = np.clip(best_t / cfg.max_range, 0.0, 1.0)
        p_drop = cfg.dropout + 0.6 * frac**3 * (1.0 - np.clip(albedo, 0.0, 1.0))
    else:
        p_drop = cfg.returns.drop_probability(cfg, dirs_s, best_t, albedo, cos_inc)
    keep = (np.isfinite(best_t) & (rng_m >= cfg.min_range) & (rng_m <= cfg.max_range)
            & (rng.random(len(dirs)) >= p_drop))
    xyz = dirs_s[keep] * rng_m[keep, None]
    inten = np.round(np.clip(intensity[keep], 0.0, 0.99), 2)
    points = np.concatenate([xyz, inten[:, None]], axis=1).astype(np.float32)
    return Scan(points, label[keep], instance[keep])
