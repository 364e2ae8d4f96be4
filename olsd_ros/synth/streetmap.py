"""Roads and the ground raster they make: carriageway, parking, sidewalk, setback and lot zones.

Each road has bands on either side of its centreline (left = +1, right = -1). A raster cell takes
the band of the nearest road whose band is innermost (carriageway beats parking beats sidewalk),
so crossing roads cut through each other's sidewalks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olsd_ros.synth.ground import GroundMap
from olsd_ros.synth.scene import Path

CARRIAGEWAY, PARKING, SIDEWALK, SETBACK, LOT, OUTSIDE = 0, 1, 2, 3, 4, 9
RES = 0.1  # m per raster cell
ROAD, LANE_MARKING, PARKING_ID, SIDEWALK_ID, OTHER_GROUND, TERRAIN = 40, 60, 44, 48, 49, 72


@dataclass
class Road:
    """A road along `path`: `lanes` per direction of `lane_width` m (one-way: all lanes one way);
    per side (index 0 = left, 1 = right): parking, sidewalk and setback widths (m), setback label."""

    path: Path
    lanes: int
    lane_width: float
    two_way: bool
    parking: tuple[float, float]
    sidewalk: tuple[float, float]
    setback: tuple[float, float]
    setback_label: tuple[int, int]

    @property
    def half_width(self) -> float:
        return self.lanes * self.lane_width * (1.0 if self.two_way else 0.5)

    def edge(self, side: int, zone: int) -> float:
        """Distance (m) from the centreline to the outer edge of `zone` on `side` (0 left, 1 right)."""
        d = self.half_width
        for z, w in ((PARKING, self.parking[side]), (SIDEWALK, self.sidewalk[side]), (SETBACK, self.setback[side])):
            if z > zone:
                break
            d += w
        return d


def rectangle_samples(x: float, y: float, yaw: float, half_l: float, half_w: float, spacing: float) -> np.ndarray:
    """World xy samples [K, 2] covering a rectangle (centre x, y, heading yaw, half sizes; m), at most `spacing`
    m apart, edges included: what a placement claims on a raster."""
    u = np.linspace(-half_l, half_l, max(2, int(2 * half_l / spacing) + 2))
    v = np.linspace(-half_w, half_w, max(2, int(2 * half_w / spacing) + 2))
    uu, vv = np.meshgrid(u, v, indexing="ij")
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([x + c * uu - s * vv, y + s * uu + c * vv], axis=-1).reshape(-1, 2)


@dataclass
class StreetMap:
    """zone int8 [W, H] (CARRIAGEWAY..LOT), road index int8 [W, H] of the road deciding each cell,
    signed offset d and arc length s (float32 [W, H], m) along that road; origin: world xy of cell 0."""

    zone: np.ndarray
    road: np.ndarray
    offset: np.ndarray
    along: np.ndarray
    origin: np.ndarray

    def cell(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ij = np.floor((np.asarray(xy) - self.origin) / RES).astype(np.int64)
        ok = (ij >= 0).all(axis=-1) & (ij[..., 0] < self.zone.shape[0]) & (ij[..., 1] < self.zone.shape[1])
        return np.clip(ij[..., 0], 0, self.zone.shape[0] - 1), np.clip(ij[..., 1], 0, self.zone.shape[1] - 1), ok

    def zone_at(self, xy: np.ndarray) -> np.ndarray:
        i, j, ok = self.cell(xy)
        return np.where(ok, self.zone[i, j], OUTSIDE)


def _distance_fields(road: Road, origin: np.ndarray, shape: tuple[int, int], band: float,
                     step: float = 2.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unsigned distance, signed offset (left +) and arc length of each cell to the centreline,
    within `band` m of it (inf elsewhere), by stamping one polyline segment at a time."""
    dist = np.full(shape, np.inf, dtype=np.float32)
    signed = np.zeros(shape, dtype=np.float32)
    along = np.zeros(shape, dtype=np.float32)
    s_knots = np.arange(0.0, road.path.length + step, step)
    pts, _ = road.path.pose(s_knots)
    for k in range(len(pts) - 1):
        a, b = pts[k], pts[k + 1]
        lo = np.floor((np.minimum(a, b) - band - origin) / RES).astype(int)
        hi = np.ceil((np.maximum(a, b) + band - origin) / RES).astype(int)
        lo, hi = np.maximum(lo, 0), np.minimum(hi, shape)
        if (hi <= lo).any():
            continue
        gx = origin[0] + (np.arange(lo[0], hi[0]) + 0.5) * RES
        gy = origin[1] + (np.arange(lo[1], hi[1]) + 0.5) * RES
        px, py = np.meshgrid(gx - a[0], gy - a[1], indexing="ij")
        ab = b - a
        seg2 = max(float(ab @ ab), 1e-9)
        u = np.clip((px * ab[0] + py * ab[1]) / seg2, 0.0, 1.0)
        ex, ey = px - u * ab[0], py - u * ab[1]
        dd = np.sqrt(ex * ex + ey * ey)
        block = (slice(lo[0], hi[0]), slice(lo[1], hi[1]))
        better = dd < dist[block]
        side = np.where(ab[0] * py - ab[1] * px >= 0, 1.0, -1.0)
        dist[block] = np.where(better, dd, dist[block])
        signed[block] = np.where(better, side * dd, signed[block])
        along[block] = np.where(better, s_knots[k] + u * np.sqrt(seg2), along[block])
    return dist, signed, along


def _zones(road: Road, dist: np.ndarray, signed: np.ndarray) -> np.ndarray:
    """int8 zone of each cell for one road (LOT beyond its bands)."""
    zone = np.full(dist.shape, LOT, dtype=np.int8)
    for side, mask in ((0, signed >= 0), (1, signed < 0)):
        for z in (SETBACK, SIDEWALK, PARKING, CARRIAGEWAY):
            zone[mask & (dist < road.edge(side, z))] = z
    return zone


def build_street_map(roads: list[Road], lower: np.ndarray, upper: np.ndarray) -> StreetMap:
    """Rasterize the roads over the world rectangle [lower, upper] (xy, m)."""
    shape = tuple(np.ceil((upper - lower) / RES).astype(int))
    zone = np.full(shape, LOT, dtype=np.int8)
    road_id = np.full(shape, -1, dtype=np.int8)
    offset = np.zeros(shape, dtype=np.float32)
    along = np.zeros(shape, dtype=np.float32)
    for r, road in enumerate(roads):
        band = max(road.edge(0, SETBACK), road.edge(1, SETBACK)) + 0.5
        dist, signed, s = _distance_fields(road, lower, shape, band)
        z = _zones(road, dist, signed)
        wins = z < zone
        zone[wins], road_id[wins], offset[wins], along[wins] = z[wins], r, signed[wins], s[wins]
    return StreetMap(zone, road_id, offset, along, lower.astype(np.float64))


def _paved_patches(labels: np.ndarray, zone: np.ndarray, origin: np.ndarray, rng: np.random.Generator,
                   rate: float) -> None:
    """Pave some rectangles of the lots (yards, plazas, car parks): sidewalk, parking or other-ground."""
    for _ in range(int(rng.poisson(rate))):
        centre = origin + rng.uniform(0.0, 1.0, 2) * np.asarray(zone.shape) * RES
        half = rng.uniform(4.0, 25.0, 2)
        yaw = rng.uniform(0.0, np.pi)
        lo = np.maximum(np.floor((centre - half.max() - origin) / RES).astype(int), 0)
        hi = np.minimum(np.ceil((centre + half.max() - origin) / RES).astype(int), zone.shape)
        if (hi <= lo).any():
            continue
        gx = origin[0] + (np.arange(lo[0], hi[0]) + 0.5) * RES - centre[0]
        gy = origin[1] + (np.arange(lo[1], hi[1]) + 0.5) * RES - centre[1]
        px, py = np.meshgrid(gx, gy, indexing="ij")
        c, s = np.cos(yaw), np.sin(yaw)
        inside = (np.abs(c * px + s * py) < half[0]) & (np.abs(-s * px + c * py) < half[1])
        block = (slice(lo[0], hi[0]), slice(lo[1], hi[1]))
        label = rng.choice([SIDEWALK_ID, PARKING_ID, OTHER_GROUND], p=[0.45, 0.3, 0.25])
        labels[block] = np.where(inside & (zone[block] == LOT), label, labels[block])


def ground_from_map(smap: StreetMap, roads: list[Road], rng: np.random.Generator, curb: float) -> GroundMap:
    """The ground raster: raw labels, raised flags and per-cell reflectance."""
    zone, offset, along = smap.zone, smap.offset, smap.along
    labels = np.full(zone.shape, TERRAIN, dtype=np.uint16)
    labels[zone == CARRIAGEWAY] = ROAD
    labels[zone == PARKING] = PARKING_ID
    labels[zone == SIDEWALK] = SIDEWALK_ID
    for r, road in enumerate(roads):
        mine = smap.road == r
        for side, sign in ((0, 1.0), (1, -1.0)):
            here = mine & (zone == SETBACK) & (np.sign(offset + 1e-6) == sign)
            labels[here] = road.setback_label[side]
        # dashed centre line and lane dividers, solid edge lines
        lines = [k * road.lane_width for k in range(-road.lanes + 1, road.lanes)] if road.two_way else \
            [(k - road.lanes / 2) * road.lane_width for k in range(1, road.lanes)]
        carriage = mine & (zone == CARRIAGEWAY)
        for d in lines:
            dash = np.abs(offset - d) < 0.075
            if d != 0.0 or rng.random() < 0.6:
                dash &= np.mod(along, 9.0) < 3.0
            labels[carriage & dash] = LANE_MARKING
        if rng.random() < 0.5:
            edge = np.abs(np.abs(offset) - (road.half_width - 0.35)) < 0.08
            labels[carriage & edge] = LANE_MARKING
    _paved_patches(labels, zone, smap.origin, rng, (len(roads) + 1) * rng.uniform(0.0, 4.0))
    base = {ROAD: rng.uniform(0.18, 0.3), LANE_MARKING: rng.uniform(0.5, 0.75), PARKING_ID: rng.uniform(0.22, 0.34),
            SIDEWALK_ID: rng.uniform(0.28, 0.4), TERRAIN: rng.uniform(0.3, 0.42), OTHER_GROUND: rng.uniform(0.25, 0.4)}
    lut = np.zeros(256, dtype=np.float32)
    for k, v in base.items():
        lut[k] = v
    albedo = lut[labels] * (1.0 + rng.normal(0.0, 0.06, labels.shape)).astype(np.float32)
    raised = zone >= SIDEWALK
    return GroundMap(labels, raised, albedo.astype(np.float32), smap.origin, RES, curb, TERRAIN,
                     float(base[TERRAIN]))
