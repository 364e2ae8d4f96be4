"""Procedural streets: a main road (straight or curving) with 0-2 crossing roads, buildings,
fences, hedges, trees, poles, signs, parked and moving vehicles, people and bicycles.

One `urban` draw in 0..1 per scene (rural park road .. dense city street) steers most densities,
and every width, setback and count is drawn on top of it, so streets vary a lot by seed. A share of
scenes can instead be `residential` streets like KITTI's: a narrow two-way road with cars parked along
the kerbs, narrow sidewalks, paved front gardens behind hedges, street trees, rows of 2-4 storey houses.
"""

from __future__ import annotations

import numpy as np

from olsd_ros.synth import objects as ob
from olsd_ros.synth.primitives import PrimitiveList
from olsd_ros.synth.scene import Mover, Path, Scene
from olsd_ros.synth.streetmap import (
    CARRIAGEWAY,
    LOT,
    PARKING,
    SETBACK,
    SIDEWALK,
    SIDEWALK_ID,
    TERRAIN,
    Road,
    StreetMap,
    build_street_map,
    ground_from_map,
    rectangle_samples,
)

MARGIN = 95.0  # m of scene around the sensor's path (sensor range 80 m)


def _main_path(rng: np.random.Generator, length: float) -> Path:
    """A centreline of `length` m: straight, gently curving, or with one or two sharp bends."""
    ds = 0.5
    s = np.arange(0.0, length + ds, ds)
    style = rng.choice(["straight", "gentle", "bends"], p=[0.35, 0.35, 0.3])
    kappa = np.zeros_like(s)
    if style == "gentle":
        for _ in range(2):
            kappa += rng.uniform(-1, 1) / 150.0 * np.sin(2 * np.pi * s / rng.uniform(120, 400) + rng.uniform(0, 6.3))
    elif style == "bends":
        for _ in range(rng.integers(1, 3)):
            center, width = rng.uniform(0.3, 0.8) * length, rng.uniform(15, 45)
            kappa += rng.choice([-1, 1]) * rng.uniform(1 / 60, 1 / 22) * np.exp(-0.5 * ((s - center) / width) ** 2)
    heading = rng.uniform(-np.pi, np.pi) + np.r_[0.0, np.cumsum(kappa[:-1] * ds)]
    xy = np.r_[np.zeros((1, 2)), np.cumsum(np.stack([np.cos(heading), np.sin(heading)], 1)[:-1] * ds, axis=0)]
    return Path.from_points(xy)


def _residential_road(rng: np.random.Generator, path: Path) -> Road:
    """One lane each way, parking on either side or both, 1.5-3 m sidewalks, 1-3.5 m paved front gardens."""
    parking = tuple(rng.uniform(1.9, 2.3) if rng.random() < 0.6 else 0.0 for _ in range(2))
    sidewalk = tuple(rng.uniform(1.5, 3.0) for _ in range(2))
    setback = tuple(rng.uniform(1.0, 3.5) for _ in range(2))
    return Road(path, 1, rng.uniform(2.8, 3.3), True, parking, sidewalk, setback, (SIDEWALK_ID, SIDEWALK_ID))


def _road(rng: np.random.Generator, path: Path, urban: float) -> Road:
    lanes = int(rng.choice([1, 2], p=[0.7, 0.3]))
    two_way = rng.random() > 0.15
    lane_w = rng.uniform(2.9, 3.7)
    parking = tuple(rng.uniform(1.9, 2.6) if rng.random() < 0.2 + 0.55 * urban else 0.0 for _ in range(2))
    sidewalk = tuple(rng.uniform(1.8, 5.0) if rng.random() < 0.5 + 0.6 * urban else 0.0 for _ in range(2))
    setback = tuple(rng.uniform(0.0, 3.0) if rng.random() < urban else rng.uniform(1.0, 7.0) for _ in range(2))
    setback_label = tuple(SIDEWALK_ID if rng.random() < urban else TERRAIN for _ in range(2))
    return Road(path, lanes, lane_w, two_way, parking, sidewalk, setback, setback_label)


def _crossings(rng: np.random.Generator, main: Path, s_lo: float, s_hi: float, urban: float) -> list[Path]:
    """0-2 straight roads crossing the main one between arc lengths s_lo and s_hi."""
    n = int(rng.choice([0, 1, 2], p=[0.45 - 0.2 * urban, 0.4, 0.15 + 0.2 * urban]))
    out = []
    for s in np.sort(rng.uniform(s_lo, s_hi, n)):
        xy, h = main.pose(s)
        h = float(h) + np.pi / 2 + rng.normal(0.0, 0.2)
        length = 2 * MARGIN + 40
        a = -length / 2 if rng.random() < 0.75 else 0.0  # a T junction sometimes
        ts = np.linspace(a, length / 2, int((length / 2 - a) / 0.5) + 1)
        side = rng.choice([-1.0, 1.0])
        out.append(Path.from_points(xy + side * ts[:, None] * np.array([np.cos(h), np.sin(h)])))
    return out


class _Layout:
    """Places things on the street map without overlaps (a claimed-cell raster at the map's resolution)."""

    def __init__(self, smap: StreetMap, rng: np.random.Generator, curb: float) -> None:
        self.smap, self.rng, self.curb = smap, rng, curb
        self.claimed = np.zeros(smap.zone.shape, dtype=bool)
        self.static = PrimitiveList()
        self.next_instance = 1

    def footprint(self, x: float, y: float, yaw: float, half_l: float, half_w: float) -> np.ndarray:
        """World xy samples [K, 2] covering a rectangle (0.3 m spacing, edges included)."""
        return rectangle_samples(x, y, yaw, half_l, half_w, 0.3)

    def claim(self, x: float, y: float, yaw: float, half_l: float, half_w: float, zones: tuple[int, ...]) -> bool:
        """Claim a free rectangle whose cells are all in `zones`; False (nothing claimed) otherwise."""
        fp = self.footprint(x, y, yaw, half_l, half_w)
        i, j, ok = self.smap.cell(fp)
        if not ok.all() or not np.isin(self.smap.zone[i, j], zones).all() or self.claimed[i, j].any():
            return False
        self.claimed[i, j] = True
        return True

    def mark(self, x: float, y: float, yaw: float, half_l: float, half_w: float) -> None:
        """Claim a rectangle whatever lies there (the tracks of movers)."""
        i, j, ok = self.smap.cell(self.footprint(x, y, yaw, half_l, half_w))
        self.claimed[i[ok], j[ok]] = True

    def instance(self) -> int:
        self.next_instance += 1
        return self.next_instance - 1

    def placer(self, x: float, y: float, yaw: float, instance: int = 0) -> ob.Placer:
        base = self.curb if self.smap.zone_at(np.array([x, y])) >= SIDEWALK else 0.0
        return ob.Placer(self.static, x, y, yaw, base, instance)


def _side_pose(road: Road, s: float, side: int, d: float) -> tuple[float, float, float]:
    """World x, y and the road heading at arc length s, d m out from the centreline on `side`."""
    sign = 1.0 if side == 0 else -1.0
    xy, h = road.path.pose(s, sign * d)
    return float(xy[0]), float(xy[1]), float(h)


def _buildings(lay: _Layout, road: Road, side: int, s_range: tuple[float, float], urban: float,
               residential: bool = False) -> None:
    rng = lay.rng
    if residential:
        density = rng.uniform(0.85, 0.97)
    else:
        density = np.clip(0.3 + 0.7 * urban + rng.normal(0.0, 0.15), 0.15, 0.97)
    s = s_range[0] + rng.uniform(0, 10)
    front = road.edge(side, SETBACK) + 0.2
    while s < s_range[1]:
        if residential:  # houses of 2-4 storeys in a near-continuous row
            half_l, half_d, height = rng.uniform(5.0, 10.0), rng.uniform(5.0, 8.0), rng.uniform(7.0, 14.0)
            extra = rng.uniform(0.2, 1.5)
        else:
            half_l = rng.uniform(4.0, 13.0) if urban > 0.5 else rng.uniform(4.0, 8.0)
            half_d = rng.uniform(4.0, 9.0)
            height = rng.uniform(7.0, 22.0) if rng.random() < urban else rng.uniform(4.5, 9.0)
            extra = rng.uniform(0.0, 0.6) if urban > 0.5 else rng.uniform(0.0, 3.0)
        x, y, h = _side_pose(road, s + half_l, side, front + extra)
        yaw = h if side == 0 else h + np.pi  # the builder's +y (depth) points away from the road
        cx, cy = x - np.sin(yaw) * half_d, y + np.cos(yaw) * half_d
        if rng.random() < density and lay.claim(cx, cy, yaw, half_l + 0.3, half_d + 0.3, (LOT,)):
            ob.building(lay.placer(x, y, yaw), rng, half_l, half_d, height)
        if residential:
            gap = rng.uniform(0.5, 4.0)
        elif rng.random() < urban * 0.8:
            gap = 0.0
        else:
            gap = rng.uniform(1.0, 10.0)
        s += 2 * half_l + gap


def _frontage(lay: _Layout, road: Road, side: int, s_range: tuple[float, float], urban: float,
              residential: bool = False) -> None:
    """Runs of fences or hedges along the lot line (residential: along the sidewalk, before the gardens)."""
    rng = lay.rng
    d = road.edge(side, SIDEWALK) + 0.8 if residential else road.edge(side, SETBACK) + 0.5
    if residential:
        p_fence, p_hedge = rng.uniform(0.05, 0.3), rng.uniform(1.5, 4.0)
    else:
        p_fence, p_hedge = rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9) * (1.3 - urban)
    s = s_range[0]
    while s < s_range[1]:
        run = rng.uniform(6.0, 40.0)
        kind = rng.choice(["none", "fence", "hedge"], p=np.array([1.0, p_fence, p_hedge]) / (1 + p_fence + p_hedge))
        height = rng.uniform(0.9, 2.0)
        albedo = rng.uniform(0.25, 0.5)
        for s_piece in np.arange(s, min(s + run, s_range[1]), 2.0):
            x, y, h = _side_pose(road, s_piece + 1.0, side, d)
            if kind == "fence" and lay.claim(x, y, h, 1.0, 0.1, (LOT,)):
                ob.fence(lay.placer(x, y, h), 2.0, height, albedo)
            elif kind == "hedge" and lay.claim(x, y, h, 1.0, 0.5, (LOT, SETBACK)):
                ob.hedge(lay.placer(x, y, h), rng, 2.2, height)
        s += run


def _street_furniture(lay: _Layout, road: Road, side: int, s_range: tuple[float, float], urban: float,
                      residential: bool = False) -> None:
    """Street trees, lamp posts and signs near the kerb; bicycles and standing people on the sidewalk."""
    rng = lay.rng
    kerb = road.edge(side, PARKING)
    walk = road.sidewalk[side]
    zones = (SIDEWALK, SETBACK, LOT)
    tree_gap = rng.uniform(5.0, 9.0) if residential else rng.uniform(5.0, 14.0)
    lamp_gap = rng.uniform(12.0, 35.0)
    street_trees = residential or rng.random() < 0.75
    for s in np.arange(s_range[0] + rng.uniform(0, 6), s_range[1] if street_trees else s_range[0], tree_gap):
        x, y, h = _side_pose(road, s + rng.normal(0, 0.5), side, kerb + max(0.7, 0.3 * walk) + rng.uniform(0, 0.3))
        if lay.claim(x, y, 0.0, 0.5, 0.5, zones):
            ob.tree(lay.placer(x, y, rng.uniform(0, 6.3)), rng, scale=rng.uniform(0.7, 1.2))
    for s in np.arange(s_range[0] + rng.uniform(0, 20), s_range[1], lamp_gap):
        x, y, h = _side_pose(road, s, side, kerb + 0.4)
        if lay.claim(x, y, 0.0, 0.3, 0.3, zones):
            ob.lamp_post(lay.placer(x, y, h + (np.pi / 2 if side == 1 else -np.pi / 2) + np.pi), rng)
    for s in rng.uniform(*s_range, int(rng.poisson(0.03 * (s_range[1] - s_range[0])))):
        x, y, h = _side_pose(road, s, side, kerb + 0.3)
        if lay.claim(x, y, 0.0, 0.25, 0.25, zones):
            ob.sign_post(lay.placer(x, y, h + (np.pi if side == 0 else 0.0)), rng)
    for s in rng.uniform(*s_range, int(rng.poisson(rng.uniform(0.0, 0.04) * (s_range[1] - s_range[0])))):
        x, y, _ = _side_pose(road, s, side, kerb + rng.uniform(0.2, max(0.3, walk)))
        if lay.claim(x, y, 0.0, 0.2, 0.2, zones):  # bollards, utility and traffic-light poles
            ob.pole(lay.placer(x, y, 0.0), rng)
    n_bikes = int(rng.poisson(0.01 * urban * (s_range[1] - s_range[0])))
    for s in rng.uniform(*s_range, n_bikes):
        x, y, h = _side_pose(road, s, side, kerb + rng.uniform(0.5, max(0.6, walk + road.setback[side] - 0.5)))
        if lay.claim(x, y, h, 0.9, 0.3, (SIDEWALK, SETBACK)):
            ob.bicycle(lay.placer(x, y, h + rng.normal(0, 0.3), lay.instance()), rng)
    n_people = int(rng.poisson(0.012 * (0.3 + urban) * (s_range[1] - s_range[0])))
    for s in rng.uniform(*s_range, n_people):
        x, y, h = _side_pose(road, s, side, kerb + rng.uniform(0.4, max(0.5, walk + road.setback[side])))
        if lay.claim(x, y, 0.0, 0.35, 0.35, (SIDEWALK, SETBACK, LOT)):
            ob.person(lay.placer(x, y, rng.uniform(0, 6.3), lay.instance()), rng)


def _heading_near(roads: list[Road], xy: np.ndarray) -> float:
    """Heading (rad) of the road whose centreline passes nearest to xy."""
    best, head = np.inf, 0.0
    for road in roads:
        d = np.linalg.norm(road.path.xy - xy, axis=1)
        k = int(d.argmin())
        if d[k] < best:
            best, head = d[k], float(road.path.heading[k])
    return head


def _backfill(lay: _Layout, roads: list[Road], lower: np.ndarray, upper: np.ndarray, urban: float) -> None:
    """More blocks and houses deeper in the lots, squared to the nearest road, with alleys between."""
    rng = lay.rng
    area = float(np.prod(upper - lower))
    for x, y in rng.uniform(lower, upper, (int(rng.poisson(area / 220.0 * (0.15 + urban))), 2)):
        half_l, half_d = rng.uniform(4.0, 12.0), rng.uniform(4.0, 9.0)
        yaw = _heading_near(roads, np.array([x, y])) + rng.choice([0.0, np.pi / 2]) + rng.normal(0, 0.05)
        if lay.claim(x, y, yaw, half_l + 1.5, half_d + 1.5, (LOT,)):
            height = rng.uniform(7.0, 22.0) if rng.random() < urban else rng.uniform(4.5, 9.0)
            c, s = np.cos(yaw), np.sin(yaw)
            ob.building(lay.placer(x + s * half_d, y - c * half_d, yaw), rng, half_l, half_d, height)


def _greenery(lay: _Layout, lower: np.ndarray, upper: np.ndarray, urban: float) -> None:
    """Trees and bushes scattered over the lots and setbacks (parks, gardens, woodland)."""
    rng = lay.rng
    area = float(np.prod(upper - lower))
    for kind, rate in (("tree", 0.012 * (1.2 - urban) * rng.uniform(0.3, 1.5)),
                       ("bush", 0.01 * (1.2 - urban) * rng.uniform(0.2, 1.5))):
        for x, y in rng.uniform(lower, upper, (int(rng.poisson(rate * area)), 2)):
            zones = (LOT, SETBACK) if kind == "tree" else (LOT, SETBACK, SIDEWALK)
            if lay.claim(x, y, 0.0, 0.5, 0.5, zones):
                build = ob.tree if kind == "tree" else ob.bush
                build(lay.placer(x, y, rng.uniform(0, 6.3)), rng)


def _parked(lay: _Layout, road: Road, side: int, s_range: tuple[float, float], urban: float,
            residential: bool = False) -> None:
    """Cars (and the odd truck) in the parking lane, nose in the direction of traffic on their side."""
    rng = lay.rng
    if road.parking[side] <= 0:
        return
    fill = rng.uniform(0.1, 0.5) if residential else rng.uniform(0.3, 0.95)
    d = road.half_width + road.parking[side] / 2
    s = s_range[0] + rng.uniform(0, 5)
    while s < s_range[1]:
        big = rng.random() < 0.03
        half_l = 4.0 if big else 2.4
        x, y, h = _side_pose(road, s + half_l, side, d + rng.normal(0, 0.1))
        yaw = h + (np.pi if side == 0 and road.two_way else 0.0) + rng.normal(0, 0.03)
        if rng.random() < fill and lay.claim(x, y, yaw, half_l, 1.0, (PARKING, SIDEWALK, CARRIAGEWAY)):
            build = ob.truck if big else ob.car
            build(lay.placer(x, y, yaw, lay.instance()), rng)
        s += 2 * half_l + rng.uniform(0.4, 3.5)


def _lot_parking(lay: _Layout, lower: np.ndarray, upper: np.ndarray, urban: float) -> None:
    """A few cars standing in driveways and yards."""
    rng = lay.rng
    for x, y in rng.uniform(lower, upper, (int(rng.poisson(rng.uniform(0, 20) * urban)), 2)):
        yaw = rng.uniform(0, 2 * np.pi)
        if lay.claim(x, y, yaw, 2.5, 1.1, (LOT, SETBACK)):
            ob.car(lay.placer(x, y, yaw, lay.instance()), rng)


class _Traffic:
    """Movers on lanes and sidewalks, kept clear of the sensor's vehicle and of each other."""

    def __init__(self, rng: np.random.Generator, times: np.ndarray, ego: tuple[np.ndarray, np.ndarray]) -> None:
        self.rng, self.times = rng, times
        self.tracks: list[tuple[np.ndarray, np.ndarray, float, float]] = [(ego[0], ego[1], 2.8, 1.3)]
        self.movers: list[Mover] = []

    def _clear(self, xy: np.ndarray, head: np.ndarray, half_l: float, half_w: float) -> bool:
        """True if the track keeps clear of every accepted one (measured in the other's frame)."""
        for oxy, ohead, ol, ow in self.tracks:
            rel = xy - oxy
            c, s = np.cos(ohead), np.sin(ohead)
            along, across = np.abs(c * rel[:, 0] + s * rel[:, 1]), np.abs(-s * rel[:, 0] + c * rel[:, 1])
            cd, sd = np.abs(np.cos(head - ohead)), np.abs(np.sin(head - ohead))
            if ((along < ol + cd * half_l + sd * half_w + 1.0) & (across < ow + sd * half_l + cd * half_w + 0.3)).any():
                return False
        return True

    def add(self, body: PrimitiveList, path: Path, s0: float, speed: float, offset: float,
            half_l: float, half_w: float) -> None:
        xy, head = path.pose(s0 + speed * self.times, offset)
        inside = (s0 + speed * self.times > 0) & (s0 + speed * self.times < path.length)
        if inside.all() and self._clear(xy, head, half_l, half_w):
            self.tracks.append((xy, head, half_l, half_w))
            self.movers.append(Mover(body.build(), path, s0, speed, offset))


def _moving(traffic: _Traffic, roads: list[Road], ego_s: tuple[float, float], urban: float, next_id: int) -> None:
    rng = traffic.rng
    for r, road in enumerate(roads):
        path = road.path
        lo, hi = (ego_s[0] - 70, ego_s[1] + 80) if r == 0 else (path.length / 2 - 70, path.length / 2 + 70)
        lo, hi = max(lo, 5.0), min(hi, path.length - 5.0)
        for _ in range(int(rng.poisson(rng.uniform(1.0, 6.0)))):  # cars and trucks
            lane = int(rng.integers(road.lanes))
            forward = not road.two_way or rng.random() < 0.5
            lane_pos = -(lane + 0.5) if road.two_way else lane + 0.5 - road.lanes / 2
            offset = lane_pos * road.lane_width
            speed = rng.uniform(4.0, 14.0)
            if not forward:
                offset, speed = -offset, -speed
            body = PrimitiveList()
            big = rng.random() < 0.04
            half = (ob.truck if big else ob.car)(ob.Placer(body, 0.0, 0.0, 0.0, instance=next_id), rng,
                                                 label=258 if big else 252)
            traffic.add(body, path, rng.uniform(lo, hi), speed, offset, half[0], half[1])
            next_id += 1
        for _ in range(int(rng.poisson(rng.uniform(0.5, 3.0) * (0.3 + urban)))):  # pedestrians
            side = int(rng.integers(2))
            d = road.edge(side, PARKING) + rng.uniform(0.4, max(0.6, road.sidewalk[side] + road.setback[side] - 0.4))
            body = PrimitiveList()
            ob.person(ob.Placer(body, 0.0, 0.0, 0.0, instance=next_id), rng, label=254)
            speed = rng.choice([-1.0, 1.0]) * rng.uniform(0.7, 1.7)
            traffic.add(body, path, rng.uniform(lo, hi), speed, d if side == 0 else -d, 0.35, 0.35)
            next_id += 1
        if rng.random() < 0.35:  # a cyclist near the right edge
            body = PrimitiveList()
            ob.bicyclist(ob.Placer(body, 0.0, 0.0, 0.0, instance=next_id), rng, label=253)
            traffic.add(body, path, rng.uniform(lo, hi), rng.uniform(3.0, 7.0), -(road.half_width - 0.8), 0.95, 0.4)
            next_id += 1


def street_scene(rng: np.random.Generator, times: np.ndarray, residential: float = 0.0) -> Scene:
    """A street scene for a sensor on a car driving along the main road during `times` (s); a residential
    street (module doc) with probability `residential` (0: no extra draw, the same scenes as before)."""
    is_residential = residential > 0.0 and bool(rng.random() < residential)
    urban = float(rng.uniform(0.5, 0.8)) if is_residential else float(rng.beta(1.6, 1.3))
    duration = float(times[-1]) if len(times) else 0.0
    ego_speed = rng.uniform(3.0, 12.0) if rng.random() > 0.08 else 0.0
    travel = ego_speed * duration
    main = _main_path(rng, travel + 2 * MARGIN + 40)
    ego_s0 = MARGIN + 20
    def road_along(path: Path) -> Road:
        return _residential_road(rng, path) if is_residential else _road(rng, path, urban)

    roads = [road_along(main)]
    roads += [road_along(p) for p in _crossings(rng, main, ego_s0 - 10, ego_s0 + travel + 50, urban)]
    main_road = roads[0]
    ego_offset = -0.5 * main_road.lane_width if main_road.two_way else 0.0
    ego_xy, ego_head = main.pose(ego_s0 + ego_speed * times, ego_offset)
    lower, upper = ego_xy.min(axis=0) - MARGIN, ego_xy.max(axis=0) + MARGIN
    smap = build_street_map(roads, lower, upper)
    ground = ground_from_map(smap, roads, rng, curb=rng.uniform(0.08, 0.16))

    lay = _Layout(smap, rng, ground.curb)
    traffic = _Traffic(rng, times, (ego_xy, ego_head))
    _moving(traffic, roads, (ego_s0, ego_s0 + travel), urban, 1000)
    for xy, head, half_l, half_w in traffic.tracks:  # keep static things off the movers' tracks
        for k in range(0, len(xy), 3):
            lay.mark(float(xy[k, 0]), float(xy[k, 1]), float(head[k]), half_l + 0.3, half_w + 0.3)
    for road in roads:
        s_range = (0.0, road.path.length)
        for side in (0, 1):
            _parked(lay, road, side, s_range, urban, is_residential)
            _buildings(lay, road, side, s_range, urban, is_residential)
            _street_furniture(lay, road, side, s_range, urban, is_residential)
            _frontage(lay, road, side, s_range, urban, is_residential)
    _backfill(lay, roads, lower, upper, urban)
    _lot_parking(lay, lower, upper, urban)
    _greenery(lay, lower, upper, urban)
    tilt = np.radians(rng.uniform(0.1, 0.6))
    return Scene(ground, lay.static.build(), traffic.movers, main, ego_s0, ego_speed, ego_offset, 1.73, tilt)
