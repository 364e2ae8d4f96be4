"""Procedural rooms: floor, walls and ceiling of a 2.6-10 m room, doors, windows and furniture
(tables, chairs, sofas, beds, cabinets, shelves, lamps and plants), with the sensor moving on a
loop through the free middle of the room. Labels are the indoor taxonomy's ids.
"""

from __future__ import annotations

import numpy as np

from olsd_ros.spec import INDOOR_SENSOR_HEIGHT
from olsd_ros.synth.ground import GroundMap
from olsd_ros.synth.objects import Placer
from olsd_ros.synth.primitives import BOX, CYLINDER, ELLIPSOID, PrimitiveList
from olsd_ros.synth.scene import Path, Scene

FLOOR, WALL, CEILING, DOOR, WINDOW, TABLE, CHAIR, SOFA, BED, CABINET, SHELF, OTHER = range(1, 13)
RES = 0.05


def table(p: Placer, rng: np.random.Generator) -> tuple[float, float]:
    hl, hw, h = rng.uniform(0.4, 1.0), rng.uniform(0.35, 0.5), rng.uniform(0.7, 0.78)
    a = rng.uniform(0.3, 0.6)
    p.part(BOX, 0, 0, h - 0.02, (hl, hw, 0.02), TABLE, a)
    for sx in (-1, 1):
        for sy in (-1, 1):
            p.part(BOX, sx * (hl - 0.05), sy * (hw - 0.05), (h - 0.04) / 2, (0.025, 0.025, (h - 0.04) / 2), TABLE, a)
    return hl, hw


def chair(p: Placer, rng: np.random.Generator) -> tuple[float, float]:
    a = rng.uniform(0.2, 0.5)
    p.part(BOX, 0, 0, 0.45, (0.22, 0.22, 0.025), CHAIR, a)
    p.part(BOX, -0.2, 0, 0.7, (0.02, 0.21, 0.22), CHAIR, a)
    for sx in (-1, 1):
        for sy in (-1, 1):
            p.part(BOX, sx * 0.19, sy * 0.19, 0.21, (0.015, 0.015, 0.21), CHAIR, a)
    return 0.24, 0.24


def sofa(p: Placer, rng: np.random.Generator) -> tuple[float, float]:
    hl, a = rng.uniform(0.8, 1.3), rng.uniform(0.2, 0.5)
    p.part(BOX, 0, 0, 0.22, (0.45, hl, 0.22), SOFA, a)
    p.part(BOX, -0.35, 0, 0.6, (0.1, hl, 0.2), SOFA, a)
    for sy in (-1, 1):
        p.part(BOX, 0, sy * (hl - 0.08), 0.5, (0.45, 0.08, 0.1), SOFA, a)
    return 0.45, hl


def bed(p: Placer, rng: np.random.Generator) -> tuple[float, float]:
    hw, a = rng.choice([0.45, 0.7, 0.8, 0.9]), rng.uniform(0.4, 0.7)
    p.part(BOX, 0, 0, 0.27, (1.0, hw, 0.27), BED, a)
    p.part(BOX, -1.0, 0, 0.5, (0.04, hw, 0.5), BED, rng.uniform(0.2, 0.5))
    return 1.04, hw


def cabinet(p: Placer, rng: np.random.Generator) -> tuple[float, float]:
    hd, hl, h = rng.uniform(0.2, 0.3), rng.uniform(0.3, 1.0), rng.uniform(0.5, 2.1)
    p.part(BOX, 0, 0, h / 2, (hd, hl, h / 2), CABINET, rng.uniform(0.3, 0.6))
    return hd, hl


def shelf(p: Placer, rng: np.random.Generator) -> tuple[float, float]:
    hl, h, a = rng.uniform(0.35, 0.9), rng.uniform(1.0, 2.2), rng.uniform(0.3, 0.6)
    for sy in (-1, 1):
        p.part(BOX, 0, sy * hl, h / 2, (0.16, 0.015, h / 2), SHELF, a)
    for z in np.arange(0.05, h, 0.38):
        p.part(BOX, 0, 0, z, (0.16, hl, 0.015), SHELF, a)
        if rng.random() < 0.6:  # things on the shelf
            p.part(BOX, 0, rng.uniform(-0.5, 0.5) * hl, z + 0.12, (0.1, hl * 0.3, 0.1), OTHER, rng.uniform(0.2, 0.7))
    return 0.17, hl


def other(p: Placer, rng: np.random.Generator) -> tuple[float, float]:
    """A floor lamp, a potted plant, a bin or a box."""
    kind = rng.integers(4)
    a = rng.uniform(0.2, 0.7)
    if kind == 0:
        p.part(CYLINDER, 0, 0, 0.8, (0.02, 0.02, 0.8), OTHER, a)
        p.part(ELLIPSOID, 0, 0, 1.6, (0.2, 0.2, 0.15), OTHER, a)
    elif kind == 1:
        p.part(CYLINDER, 0, 0, 0.15, (0.15, 0.15, 0.15), OTHER, a)
        p.part(ELLIPSOID, 0, 0, 0.6, (0.3, 0.3, 0.35), OTHER, 0.4, porosity=0.2)
    elif kind == 2:
        p.part(CYLINDER, 0, 0, 0.2, (0.15, 0.15, 0.2), OTHER, a)
    else:
        p.part(BOX, 0, 0, 0.2, (0.25, 0.2, 0.2), OTHER, a)
    return 0.3, 0.3


WALL_FURNITURE = (cabinet, shelf, sofa, bed, table, other)
FREE_FURNITURE = (table, chair, chair, other, sofa)


class _Floorplan:
    """Claims rectangles on the room's floor (RES m cells); the sensor's loop is claimed first."""

    def __init__(self, width: float, depth: float) -> None:
        self.claimed = np.zeros((int(width / RES), int(depth / RES)), dtype=bool)

    def claim(self, x: float, y: float, yaw: float, hl: float, hw: float) -> bool:
        u, v = np.meshgrid(np.arange(-hl, hl + RES, RES), np.arange(-hw, hw + RES, RES), indexing="ij")
        c, s = np.cos(yaw), np.sin(yaw)
        i = np.floor((x + c * u - s * v) / RES).astype(int).ravel()
        j = np.floor((y + s * u + c * v) / RES).astype(int).ravel()
        if (i < 0).any() or (j < 0).any() or (i >= self.claimed.shape[0]).any() or (j >= self.claimed.shape[1]).any():
            return False
        if self.claimed[i, j].any():
            return False
        self.claimed[i, j] = True
        return True


def _shell(out: PrimitiveList, rng: np.random.Generator, w: float, d: float, h: float) -> None:
    """Walls (15 cm), ceiling, 1-2 doors and 0-4 windows; door and window leaves stand 2 cm proud."""
    t = 0.15
    wall_a, ceil_a = rng.uniform(0.5, 0.8), rng.uniform(0.5, 0.8)
    walls = [((w / 2, -t / 2), 0.0, w / 2 + t), ((w / 2, d + t / 2), 0.0, w / 2 + t),
             ((-t / 2, d / 2), np.pi / 2, d / 2 + t), ((w + t / 2, d / 2), np.pi / 2, d / 2 + t)]
    for (cx, cy), yaw, half in walls:
        out.add(BOX, (cx, cy, h / 2), (half, t / 2, h / 2 + 0.1), yaw, WALL, wall_a)
    out.add(BOX, (w / 2, d / 2, h + 0.05), (w / 2 + t, d / 2 + t, 0.05), 0.0, CEILING, ceil_a)
    for k, n, size, z, label, porosity in ((0, rng.integers(1, 3), (0.45, 1.03), 1.03, DOOR, 0.0),
                                           (1, rng.integers(0, 5), (0.6, 0.6), 1.5, WINDOW, 0.3)):
        for _ in range(n):
            (cx, cy), yaw, half = walls[rng.integers(4)]
            along = rng.uniform(-half + 0.4 + size[0], half - 0.4 - size[0])
            c, s = np.cos(yaw), np.sin(yaw)
            zc = z + (rng.uniform(-0.2, 0.2) if k else 0.0)
            out.add(BOX, (cx + c * along, cy + s * along, zc), (size[0], t / 2 + 0.02, size[1]), yaw, label,
                    rng.uniform(0.3, 0.7) if k == 0 else 0.15, porosity=porosity)


def room_scene(rng: np.random.Generator, times: np.ndarray) -> Scene:
    """A furnished room and the sensor's loop through it during `times` (s)."""
    w, d = rng.uniform(2.6, 10.0, 2)
    h = rng.uniform(2.4, 3.2)
    out = PrimitiveList()
    _shell(out, rng, w, d, h)
    plan = _Floorplan(w, d)
    # the sensor loops around an ellipse in the middle of the room
    rx, ry = min(0.25 * w, 1.2) * rng.uniform(0.3, 1.0), min(0.25 * d, 1.2) * rng.uniform(0.3, 1.0)
    speed = rng.uniform(0.2, 0.5) * rng.choice([-1.0, 1.0])
    travel = abs(speed) * (float(times[-1]) if len(times) else 0.0)
    laps = 2 + int(np.ceil(2 * travel / (2 * np.pi * min(rx, ry))))
    ang = np.linspace(0, 2 * np.pi * laps, 400 * laps) * rng.choice([-1, 1]) + rng.uniform(0, 2 * np.pi)
    loop = Path.from_points(np.stack([w / 2 + rx * np.cos(ang), d / 2 + ry * np.sin(ang)], axis=1))
    for k in range(0, 400, 4):
        plan.claim(float(loop.xy[k, 0]), float(loop.xy[k, 1]), 0.0, 0.45, 0.45)
    n_wall = int(rng.integers(2, 5 + int(w + d)))
    for _ in range(n_wall):  # against a wall, facing into the room
        build = WALL_FURNITURE[rng.integers(len(WALL_FURNITURE))]
        side = rng.integers(4)
        yaw = (0.0, np.pi, np.pi / 2, -np.pi / 2)[side]
        seed = rng.integers(1 << 31)
        hd, hl = build(Placer(PrimitiveList(), 0.0, 0.0, 0.0), np.random.default_rng(seed))
        along = rng.uniform(hl, (d if side < 2 else w) - hl)
        x, y = ((hd + 0.03, along), (w - hd - 0.03, along), (along, hd + 0.03), (along, d - hd - 0.03))[side]
        if plan.claim(x, y, yaw, hd, hl):
            build(Placer(out, x, y, yaw), np.random.default_rng(seed))
    for _ in range(int(rng.integers(1, 3 + int(w * d / 6)))):  # free-standing
        build = FREE_FURNITURE[rng.integers(len(FREE_FURNITURE))]
        x, y, yaw = rng.uniform(0.3, w - 0.3), rng.uniform(0.3, d - 0.3), rng.uniform(0, 2 * np.pi)
        seed = rng.integers(1 << 31)
        hl, hw = build(Placer(PrimitiveList(), 0.0, 0.0, 0.0), np.random.default_rng(seed))
        if plan.claim(x, y, yaw, hl + 0.05, hw + 0.05):
            build(Placer(out, x, y, yaw), np.random.default_rng(seed))
    ground = GroundMap(np.full((1, 1), FLOOR, np.uint16), np.zeros((1, 1), bool), np.full((1, 1), 0.4, np.float32),
                       np.array([-100.0, -100.0]), 200.0, 0.0, FLOOR, 0.4)
    s0 = loop.length / 2
    return Scene(ground, out.build(), [], loop, s0, speed, 0.0, INDOOR_SENSOR_HEIGHT, np.radians(0.3), 0.0)
