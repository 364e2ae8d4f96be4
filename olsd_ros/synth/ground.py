"""The ground of a scene: a 2D raster of raw class ids over the world plane, two height levels.

Cells flagged `raised` (sidewalks, terrain) lie `curb` metres above the rest (road, parking),
so kerbs are vertical steps. Outside the raster the ground is `outside_label`, raised.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BISECT_STEPS = 8


@dataclass
class GroundMap:
    """labels uint16 [W, H] raw ids over cells of `res` m from `origin` (x, y of cell [0, 0]'s corner);
    raised bool [W, H]; albedo float32 [W, H] (reflectance of each cell); curb: kerb height (m)."""

    labels: np.ndarray
    raised: np.ndarray
    albedo: np.ndarray
    origin: np.ndarray
    res: float
    curb: float
    outside_label: int
    outside_albedo: float = 0.3

    def _cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ij = np.floor((xy - self.origin) / self.res).astype(np.int64)
        inside = (ij >= 0).all(axis=1) & (ij[:, 0] < self.labels.shape[0]) & (ij[:, 1] < self.labels.shape[1])
        return np.clip(ij[:, 0], 0, self.labels.shape[0] - 1), np.clip(ij[:, 1], 0, self.labels.shape[1] - 1), inside

    def label_at(self, xy: np.ndarray) -> np.ndarray:
        """uint16 [N] raw ids at world xy [N, 2]."""
        i, j, inside = self._cells(xy)
        return np.where(inside, self.labels[i, j], self.outside_label).astype(np.uint16)

    def albedo_at(self, xy: np.ndarray) -> np.ndarray:
        i, j, inside = self._cells(xy)
        return np.where(inside, self.albedo[i, j], self.outside_albedo).astype(np.float32)

    def height_at(self, xy: np.ndarray) -> np.ndarray:
        """float64 [N] ground height (m) at world xy [N, 2]."""
        i, j, inside = self._cells(xy)
        return np.where(~inside | self.raised[i, j], self.curb, 0.0)

    def raycast(self, origin: np.ndarray, dirs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Distance t [N] (inf if the ray never meets the ground) and normals [N, 3] for world rays."""
        t = np.full(len(dirs), np.inf)
        normal = np.tile(np.array([0.0, 0.0, 1.0]), (len(dirs), 1))
        down = np.nonzero(dirs[:, 2] < -1e-6)[0]
        if not len(down):
            return t, normal
        d = dirs[down]
        t_top = (origin[2] - self.curb) / -d[:, 2]
        t_low = origin[2] / -d[:, 2]
        top_hit = self.height_at(origin[:2] + t_top[:, None] * d[:, :2]) > 0
        low_hit = self.height_at(origin[:2] + t_low[:, None] * d[:, :2]) == 0
        t_sel = np.where(top_hit, t_top, np.where(low_hit, t_low, np.nan))
        kerb = np.isnan(t_sel)
        if kerb.any():  # the beam passes the upper level over low ground, then meets a kerb face
            lo, hi = t_top[kerb], t_low[kerb]
            dk = d[kerb]
            for _ in range(BISECT_STEPS):
                mid = 0.5 * (lo + hi)
                up = self.height_at(origin[:2] + mid[:, None] * dk[:, :2]) > 0
                hi, lo = np.where(up, mid, hi), np.where(up, lo, mid)
            t_sel[kerb] = hi
            horiz = -dk[:, :2] / np.maximum(np.linalg.norm(dk[:, :2], axis=1, keepdims=True), 1e-9)
            nk = np.zeros((len(dk), 3))
            nk[:, :2] = horiz
            sub = normal[down]
            sub[kerb] = nk
            normal[down] = sub
        t[down] = t_sel
        return t, normal
