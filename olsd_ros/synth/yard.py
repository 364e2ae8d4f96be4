"""Procedural yards: a paved courtyard 6-18 m across, closed by buildings, walls and fences with 1-3 openings,
with parked cars, bicycles, bushes, trees, poles and people, crossed slowly by a small robot whose sensor sits
0.5-1.3 m above the ground. The surroundings of the real 32-ring message (docs/sim_vs_real.md): close range
(beyond its platform, median 4 m) under open sky, in the street taxonomy.
"""

from __future__ import annotations

import numpy as np

from olsd_ros.synth import objects as ob
from olsd_ros.synth.ground import GroundMap
from olsd_ros.synth.primitives import BOX, PrimitiveList
from olsd_ros.synth.scene import Path, Scene
from olsd_ros.synth.streetmap import OTHER_GROUND, PARKING_ID, RES, ROAD, SIDEWALK_ID, TERRAIN, rectangle_samples

MARGIN = 60.0  # m of ground raster around the yard (what the openings show)
CLEAR = 1.2  # m kept free on either side of the robot's path


class _Claims:
    """Free-space raster of the yard (RES m cells): rectangles are placed without overlaps, off the robot's way."""

    def __init__(self, lower: np.ndarray, upper: np.ndarray) -> None:
        self.origin = lower
        self.taken = np.zeros(np.ceil((upper - lower) / RES).astype(int), dtype=bool)

    def _cells(self, x: float, y: float, yaw: float, half_l: float, half_w: float) -> tuple[np.ndarray, ...]:
        xy = rectangle_samples(x, y, yaw, half_l, half_w, 0.2)
        ij = np.floor((xy - self.origin) / RES).astype(int)
        ok = (ij >= 0).all(axis=1) & (ij < self.taken.shape).all(axis=1)
        return ij[:, 0], ij[:, 1], ok

    def claim(self, x: float, y: float, yaw: float, half_l: float, half_w: float) -> bool:
        i, j, ok = self._cells(x, y, yaw, half_l, half_w)
        if not ok.all() or self.taken[i, j].any():
            return False
        self.taken[i, j] = True
        return True

    def mark(self, x: float, y: float, yaw: float, half_l: float, half_w: float) -> None:
        i, j, ok = self._cells(x, y, yaw, half_l, half_w)
        self.taken[i[ok], j[ok]] = True


def _ground(rng: np.random.Generator, half: np.ndarray) -> GroundMap:
    """Paving inside the yard (sidewalk, with parking or other-ground patches and a lawn sometimes); a road
    and terrain beyond the enclosure."""
    lower = -half - MARGIN
    shape = np.ceil(2 * (half + MARGIN) / RES).astype(int)
    x = lower[0] + (np.arange(shape[0]) + 0.5) * RES
    y = lower[1] + (np.arange(shape[1]) + 0.5) * RES
    px, py = np.meshgrid(x, y, indexing="ij")
    inside = (np.abs(px) < half[0]) & (np.abs(py) < half[1])
    labels = np.full(shape, TERRAIN, dtype=np.uint16)
    road_x = rng.choice([-1.0, 1.0]) * (half[0] + rng.uniform(11.0, 18.0))  # beyond the buildings of a side
    labels[np.abs(px - road_x) < rng.uniform(3.0, 5.0)] = ROAD
    labels[inside] = SIDEWALK_ID
    for _ in range(int(rng.integers(0, 3))):
        cx, cy = rng.uniform(-1, 1, 2) * half
        hx, hy = rng.uniform(1.5, 5.0, 2)
        patch = inside & (np.abs(px - cx) < hx) & (np.abs(py - cy) < hy)
        labels[patch] = rng.choice([PARKING_ID, OTHER_GROUND, TERRAIN], p=[0.4, 0.3, 0.3])
    base = {ROAD: 0.22, PARKING_ID: 0.28, SIDEWALK_ID: rng.uniform(0.28, 0.4), TERRAIN: rng.uniform(0.3, 0.42),
            OTHER_GROUND: 0.3}
    lut = np.zeros(256, dtype=np.float32)
    for k, v in base.items():
        lut[k] = v
    albedo = (lut[labels] * (1.0 + rng.normal(0.0, 0.06, labels.shape))).astype(np.float32)
    return GroundMap(labels, np.zeros(shape, dtype=bool), albedo, lower, RES, 0.0, TERRAIN, base[TERRAIN])


def _enclosure(out: PrimitiveList, rng: np.random.Generator, half: np.ndarray, claims: _Claims) -> None:
    """Each side of the yard: buildings (their fronts on the side, extending outward), walls or fences, and
    1-3 openings over all sides."""
    sides = [(np.array([0.0, half[1]]), 0.0, half[0]), (np.array([0.0, -half[1]]), np.pi, half[0]),
             (np.array([half[0], 0.0]), -np.pi / 2, half[1]), (np.array([-half[0], 0.0]), np.pi / 2, half[1])]
    openings = set(rng.choice(4, size=int(rng.integers(1, 4)), replace=False).tolist())
    for k, (mid, yaw, half_len) in enumerate(sides):
        tangent = np.array([np.cos(yaw), np.sin(yaw)])
        gap = (rng.uniform(-0.6, 0.6) * half_len, rng.uniform(1.5, 4.0)) if k in openings else None
        t = -half_len
        while t < half_len:
            length = min(rng.uniform(4.0, 16.0), half_len - t)
            centre = t + length / 2
            if gap is not None and abs(centre - gap[0]) < gap[1] + length / 2:
                t = max(t + 0.5, gap[0] + gap[1])  # the opening
                continue
            x, y = mid + centre * tangent
            kind = rng.choice(["building", "wall", "fence", "hedge"], p=[0.7, 0.15, 0.1, 0.05])
            p = ob.Placer(out, float(x), float(y), yaw)
            if kind == "building":
                ob.building(p, rng, length / 2, rng.uniform(4.0, 9.0), rng.uniform(5.0, 16.0))
            elif kind == "wall":
                height = rng.uniform(2.0, 4.0)
                p.part(BOX, 0.0, 0.15, height / 2, (length / 2, 0.15, height / 2), 50, rng.uniform(0.3, 0.55))
            elif kind == "fence":
                ob.fence(p, length, rng.uniform(1.5, 2.5), rng.uniform(0.25, 0.5))
            else:
                ob.hedge(p, rng, length, rng.uniform(1.0, 2.0))
            claims.mark(float(x), float(y), yaw, length / 2, 1.0)
            t += length


def _clutter(out: PrimitiveList, rng: np.random.Generator, half: np.ndarray, claims: _Claims) -> None:
    """Cars, bicycles, bushes, trees, poles, sign posts and standing people inside the yard."""
    def spots(n: int) -> np.ndarray:
        return rng.uniform(-1.0, 1.0, (n, 2)) * (half - 0.8)

    instance = 1
    for x, y in spots(int(rng.integers(0, 4))):
        yaw = float(rng.choice([0.0, np.pi / 2]) + rng.normal(0, 0.1))
        if claims.claim(x, y, yaw, 2.6, 1.1):
            ob.car(ob.Placer(out, x, y, yaw, instance=instance), rng)
            instance += 1
    for x, y in spots(int(rng.integers(0, 5))):
        yaw = float(rng.uniform(0, np.pi))
        if claims.claim(x, y, yaw, 0.9, 0.3):
            ob.bicycle(ob.Placer(out, x, y, yaw, instance=instance), rng)
            instance += 1
    for x, y in spots(int(rng.integers(0, 3))):
        if claims.claim(x, y, 0.0, 0.35, 0.35):
            ob.person(ob.Placer(out, x, y, float(rng.uniform(0, 6.3)), instance=instance), rng)
            instance += 1
    builders = ((ob.bush, int(rng.integers(0, 6)), 0.8), (ob.tree, int(rng.integers(0, 3)), 0.6),
                (ob.pole, int(rng.integers(0, 4)), 0.25), (ob.sign_post, int(rng.integers(0, 2)), 0.25))
    for build, n, radius in builders:
        for x, y in spots(n):
            if claims.claim(x, y, 0.0, radius, radius):
                build(ob.Placer(out, x, y, float(rng.uniform(0, 6.3))), rng)


def _robot_path(rng: np.random.Generator, half: np.ndarray) -> tuple[Path, float]:
    """A straight line through the yard at a random heading, its middle (arc length 40 m) near the yard's,
    and how far (m) the robot can drive from there before it comes within CLEAR of the enclosure."""
    heading = rng.uniform(-np.pi, np.pi)
    start = rng.uniform(-0.3, 0.3, 2) * half
    direction = np.array([np.cos(heading), np.sin(heading)])
    s = np.arange(-40.0, 40.5, 0.5)
    with np.errstate(divide="ignore"):
        room = np.where(direction > 0, half - start, start + half) / np.abs(direction)
    return Path.from_points(start + s[:, None] * direction), max(float(room.min()) - CLEAR - 0.5, 0.0)


def yard_scene(rng: np.random.Generator, times: np.ndarray) -> Scene:
    """A yard scene for a small robot crossing it during `times` (s), at 0.2-1.5 m/s (still a fifth of the
    time)."""
    half = rng.uniform(3.0, 9.0, 2)
    path, room = _robot_path(rng, half)
    duration = float(times[-1]) if len(times) else 0.0
    speed = rng.uniform(0.2, 1.5) if rng.random() > 0.2 else 0.0
    speed = min(speed, room / duration) if duration > 0 else speed  # it stays inside the yard
    s0 = 40.0  # the path's middle, inside the yard
    lower, upper = -half - 12.0, half + 12.0
    claims = _Claims(lower, upper)
    for s in np.arange(s0 - 2.0, s0 + speed * duration + 2.0, 0.5):
        xy, h = path.pose(s)
        claims.mark(float(xy[0]), float(xy[1]), float(h), 0.5, CLEAR)
    static = PrimitiveList()
    _enclosure(static, rng, half, claims)
    _clutter(static, rng, half, claims)
    mount = rng.uniform(0.5, 1.3)
    return Scene(_ground(rng, half), static.build(), [], path, s0, speed, 0.0, mount, np.radians(rng.uniform(0.1, 1.0)),
                 bounce=0.005)
