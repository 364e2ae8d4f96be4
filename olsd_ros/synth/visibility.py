"""What the scans of a sequence observed: voxels their beams crossed or ended in, kept in a
world-aligned grid of tiles so that every frame's SSC volume can ask about any scan.

`.occluded` of a frame = not observed by its own scan (olsd_ros.grid.carving, from the origin);
`.invalid` = not observed by any scan of the sequence (this grid, and the frame's own scan).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from olsd_ros.grid.carving import UNKNOWN, tri_state
from olsd_ros.spec import SceneSpec

TILE = 128  # cells per tile side


class WorldObserved:
    """Observed world cells of `voxel` m, z in [z_min, z_min + layers * voxel), in tiles of TILE^2 columns."""

    def __init__(self, voxel: float, z_min: float, layers: int) -> None:
        self.voxel, self.z_min, self.layers = voxel, z_min, layers
        self.tiles: dict[tuple[int, int], np.ndarray] = {}

    def _cells(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ijk = np.floor((pts - np.array([0.0, 0.0, self.z_min])) / self.voxel).astype(np.int64)
        return ijk, (ijk[:, 2] >= 0) & (ijk[:, 2] < self.layers)

    def _groups(self, ijk: np.ndarray) -> Iterator[tuple[tuple[int, int], np.ndarray, np.ndarray]]:
        """Yield (tile key, indices into ijk, local xy [M, 2]) per tile touched."""
        tile = ijk[:, :2] // TILE
        key = tile[:, 0] * 1_000_003 + tile[:, 1]
        order = np.argsort(key, kind="stable")
        starts = np.r_[0, np.nonzero(np.diff(key[order]))[0] + 1, len(key)]
        for a, b in zip(starts[:-1], starts[1:], strict=True):
            sel = order[a:b]
            t = (int(tile[sel[0], 0]), int(tile[sel[0], 1]))
            yield t, sel, ijk[sel, :2] - np.array(t) * TILE

    def mark(self, pts: np.ndarray) -> None:
        """Flag the cells holding world points [N, 3]."""
        ijk, ok = self._cells(pts)
        ijk = ijk[ok]
        for t, sel, local in self._groups(ijk):
            grid = self.tiles.setdefault(t, np.zeros((TILE, TILE, self.layers), dtype=bool))
            grid[local[:, 0], local[:, 1], ijk[sel, 2]] = True

    def query(self, pts: np.ndarray) -> np.ndarray:
        """bool [N]: world points [N, 3] in observed cells."""
        ijk, ok = self._cells(pts)
        out = np.zeros(len(pts), dtype=bool)
        where = np.nonzero(ok)[0]
        ijk = ijk[ok]
        for t, sel, local in self._groups(ijk):
            if t in self.tiles:
                out[where[sel]] = self.tiles[t][local[:, 0], local[:, 1], ijk[sel, 2]]
        return out

    def carve(self, origin: np.ndarray, hits: np.ndarray, stride: int = 2, chunk: int = 3_000_000) -> None:
        """Flag the cells along the beams from `origin` [3] to every `stride`-th world hit [N, 3],
        sampled every voxel length, hit cells included."""
        hits = hits[::stride]
        vec = hits - origin
        length = np.linalg.norm(vec, axis=1)
        n = np.ceil(length / self.voxel).astype(np.int64) + 1
        ends = np.cumsum(n)
        start = 0
        while start < len(hits):
            stop = max(int(np.searchsorted(ends, (ends[start - 1] if start else 0) + chunk, side="right")), start + 1)
            counts = n[start:stop]
            ray = np.repeat(np.arange(start, stop), counts)
            k = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
            frac = np.minimum((k + 0.5) * self.voxel / np.maximum(length[ray], 1e-9), 1.0)
            self.mark(origin + frac[:, None] * vec[ray])
            start = stop


def frame_visibility(points: np.ndarray, pose: np.ndarray, spec: SceneSpec,
                     world: WorldObserved) -> tuple[np.ndarray, np.ndarray]:
    """bool [X, Y, Z] `invalid` (seen by no scan) and `occluded` (not seen by this frame's scan),
    for a frame's scan points [N, >=3] (sensor frame) and its sensor pose [4, 4] in the world."""
    occluded = tri_state(points, spec) == UNKNOWN
    idx = np.argwhere(occluded)
    centres = spec.voxel_centers(idx).astype(np.float64) @ pose[:3, :3].T + pose[:3, 3]
    invalid = np.zeros_like(occluded)
    invalid[tuple(idx.T)] = ~world.query(centres)
    return invalid, occluded
