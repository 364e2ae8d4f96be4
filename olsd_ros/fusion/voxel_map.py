"""A bounded sliding-window semantic voxel map in a fixed (odometry) frame, fed with per-scan completions.

Each voxel holds occupancy log-odds and one class vote slot (class, weight: the running majority of the weighted
class votes, as in a Boyer-Moore vote), so memory is fixed by the window: 5 bytes a voxel, 63 MB for the default
512 x 512 x 48 voxels of 0.2 m. Integration gathers: every map voxel inside the completion grid's footprint is
transformed into the sensor frame and reads the completion voxel it falls in (no holes at any yaw), then adds
evidence by what that voxel is:

| completion voxel | log-odds | class vote |
|---|---|---|
| hit by the scan | + `hit` | `hit` (the completion's class there) |
| carved by a ray | - `free` | - |
| completed occupied (not seen) | + `completed` x confidence | `completed` x confidence |
| completed empty (not seen) | - `completed_free` x confidence | - |

so what a scan saw outweighs what was completed, and a completed voxel that later scans see as free is
cleared. Log-odds are clamped to +-`clamp`. The window recentres on the sensor when it moves more than
`recentre_m` from the window centre (whole-voxel shifts; voxels that leave are forgotten).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olsd_ros.errors import OlsdError
from olsd_ros.grid.carving import FREE, OCCUPIED, UNKNOWN
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE

SCALE = 1000
"""Fixed point of the stored log-odds and vote weights (int16 / uint16: log-odds within +-32, votes <= 65)."""


@dataclass(frozen=True)
class FusionConfig:
    """Window size (voxels per axis), voxel edge (m) and placement: centred on the sensor in x, y, its floor
    `below_m` under the sensor, moved when the sensor strays `recentre_m` (x, y) or `recentre_z_m` from where it
    was placed (the defaults keep a whole kitti grid, 57.2 m to its far corner, -2..4.4 m in height, inside at
    any yaw: 128 x 128 x 8 m, 82 MB); evidence weights in log-odds (see the module doc)."""

    size: tuple[int, int, int] = (640, 640, 40)
    voxel: float = 0.2
    below_m: float = 2.6
    recentre_m: float = 6.0
    recentre_z_m: float = 0.5
    hit: float = 2.0
    free: float = 1.5
    completed: float = 0.7
    completed_free: float = 0.2
    clamp: float = 6.0

    def check(self) -> None:
        if len(self.size) != 3 or min(self.size) < 2:
            raise OlsdError(f"fusion: size must be 3 voxel counts >= 2, got {self.size}")
        if not self.voxel > 0 or not 0 < self.clamp <= 30 or min(self.recentre_m, self.recentre_z_m) < 0:
            raise OlsdError(f"fusion: voxel > 0, clamp in (0, 30] and recentre_m, recentre_z_m >= 0 needed, "
                            f"got {self}")
        if min(self.hit, self.free, self.completed, self.completed_free) < 0:
            raise OlsdError(f"fusion: evidence weights must be >= 0, got {self}")

    @property
    def nbytes(self) -> int:
        return int(np.prod(self.size)) * 5


@dataclass
class MapVoxels:
    """The occupied voxels of a map: centres float32 [N, 3] (m, map frame), labels uint8 [N] learning ids,
    confidence float32 [N] in [0, 1] (occupancy probability times the class vote's share)."""

    xyz: np.ndarray
    labels: np.ndarray
    confidence: np.ndarray


class FusedMap:
    """Sliding-window semantic occupancy map; `integrate` one completion per scan, `voxels()` to read it."""

    def __init__(self, spec: SceneSpec, config: FusionConfig | None = None) -> None:
        self.spec, self.config = spec, config or FusionConfig()
        self.config.check()
        self.size = np.asarray(self.config.size, dtype=np.int64)
        self.logodds = np.zeros(self.config.size, np.int16)  # log-odds x SCALE
        self.label = np.zeros(self.config.size, np.uint8)
        self.vote = np.zeros(self.config.size, np.uint16)  # class-vote weight x SCALE
        self.origin: np.ndarray | None = None  # int64 [3]: map index of window voxel (0, 0, 0)
        self.placed = np.zeros(3)  # where the sensor was when the window was placed (m)
        self.scans = 0
        self.reset()  # writes every page now: the map's memory is taken at start, not as the sensor explores

    # ------------------------------------------------------------------------------------------- window
    def reset(self) -> None:
        """Forget everything (the window is placed again at the next scan)."""
        self.logodds.fill(0)
        self.label.fill(0)
        self.vote.fill(0)
        self.origin, self.scans = None, 0

    def _centre_on(self, position: np.ndarray) -> None:
        """Place the window around `position` (m) at the first scan; shift it when the sensor strays."""
        c = self.config
        want = np.floor((position - (0.0, 0.0, c.below_m)) / c.voxel).astype(np.int64)
        want[:2] -= self.size[:2] // 2
        if self.origin is None:
            self.origin, self.placed = want, position.copy()
            return
        offset = position - self.placed
        if np.linalg.norm(offset[:2]) <= c.recentre_m and abs(offset[2]) <= c.recentre_z_m:
            return
        self._shift(want - self.origin)
        self.origin, self.placed = want, position.copy()

    def _shift(self, delta: np.ndarray) -> None:
        """Move the window by `delta` voxels: kept voxels move, new ones start empty."""
        for grid in (self.logodds, self.label, self.vote):
            moved = np.zeros_like(grid)
            src = tuple(slice(max(d, 0), s + min(d, 0)) for d, s in zip(delta, grid.shape, strict=True))
            dst = tuple(slice(max(-d, 0), s - max(d, 0)) for d, s in zip(delta, grid.shape, strict=True))
            if all(sl.start < sl.stop for sl in src):
                moved[dst] = grid[src]
            grid[...] = moved

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) corners of the window in metres, map frame; OlsdError before the first scan."""
        if self.origin is None:
            raise OlsdError("fusion: the map is empty (no scan integrated yet)")
        lower = self.origin * self.config.voxel
        return lower, lower + self.size * self.config.voxel

    # -------------------------------------------------------------------------------------- integration
    def integrate(self, grid: np.ndarray, visibility: np.ndarray | None, pose: np.ndarray,
                  confidence: np.ndarray | None = None) -> int:
        """Merge one completion: grid uint8 [X, Y, Z] learning ids in the sensor frame (spec grid), visibility
        uint8 [X, Y, Z] its scan's tri-state (None: nothing observed), pose float [4, 4] sensor -> map,
        confidence float [X, Y, Z] in [0, 1] of the completed voxels (None: 1). Returns the map voxels updated."""
        pose = np.asarray(pose, dtype=np.float64)
        if grid.shape != tuple(self.spec.grid) or pose.shape != (4, 4) or not np.isfinite(pose).all():
            raise OlsdError(f"fusion: grid {grid.shape} must be {self.spec.grid} and pose a finite 4x4 matrix")
        self._centre_on(pose[:3, 3])
        index, flat = self._footprint(pose)
        if index.size == 0:
            self.scans += 1
            return 0
        labels = grid.reshape(-1)[flat]
        seen = np.full(flat.shape, UNKNOWN, np.uint8) if visibility is None else visibility.reshape(-1)[flat]
        code = seen * np.uint8(2) + ((labels > 0) & (labels != IGNORE))  # see _tables
        delta, weight = (t[code] for t in self._tables)
        if confidence is not None:
            conf = np.where(seen == UNKNOWN, confidence.reshape(-1)[flat], np.float32(1))
            delta, weight = delta * conf, weight * conf
        lo, limit = self.logodds.reshape(-1), int(self.config.clamp * SCALE)
        lo[index] = np.clip(lo[index] + np.rint(delta * SCALE).astype(np.int32), -limit, limit)
        voting = weight > 0
        self._vote(index[voting], labels[voting], np.rint(weight[voting] * SCALE).astype(np.int32))
        self.scans += 1
        return int(index.size)

    @property
    def _tables(self) -> tuple[np.ndarray, np.ndarray]:
        """(log-odds delta, class-vote weight) float32 [6] by code = 2 x tri-state + completed-occupied."""
        c = self.config
        delta, weight = np.zeros(6, np.float32), np.zeros(6, np.float32)
        delta[2 * UNKNOWN], delta[2 * UNKNOWN + 1] = -c.completed_free, c.completed
        delta[2 * FREE: 2 * FREE + 2] = -c.free
        delta[2 * OCCUPIED: 2 * OCCUPIED + 2] = c.hit  # a hit without a class (IGNORE) is occupied, votes nothing
        weight[2 * UNKNOWN + 1], weight[2 * OCCUPIED + 1] = c.completed, c.hit
        return delta, weight

    def _vote(self, index: np.ndarray, labels: np.ndarray, weight: np.ndarray) -> None:
        """One weighted vote per voxel into its (class, weight) slot: same class adds, another subtracts and
        takes the slot when the weight goes below zero."""
        lab, vote = self.label.reshape(-1), self.vote.reshape(-1)
        current, w = lab[index], vote[index].astype(np.int32)
        w = np.where(current == labels, w + weight, w - weight)
        lab[index] = np.where(w < 0, labels, current)
        vote[index] = np.minimum(np.abs(w), np.iinfo(np.uint16).max)

    def _footprint(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(flat window indices, flat completion-grid indices) of the window voxels whose centres fall inside
        the completion grid placed at `pose`."""
        spec, v = self.spec, self.config.voxel
        corners = np.array(np.meshgrid(*[(0.0, e) for e in spec.extent], indexing="ij")).reshape(3, -1).T
        world = (corners + spec.lower) @ pose[:3, :3].T + pose[:3, 3]
        lo = np.maximum(np.floor(world.min(0) / v).astype(np.int64) - self.origin, 0)
        hi = np.minimum(np.ceil(world.max(0) / v).astype(np.int64) - self.origin, self.size)
        if (hi <= lo).any():
            return np.empty(0, np.int64), np.empty(0, np.int64)
        # completion-grid coordinates of the window voxel centres, affine in the window index: A @ (i, j, k) + b
        inv = np.linalg.inv(pose)
        a = inv[:3, :3] * (v / spec.voxel_size)
        b = (inv[:3, :3] @ ((self.origin + 0.5) * v) + inv[:3, 3] - spec.lower) / spec.voxel_size
        axes = [np.arange(l, h, dtype=np.float32) for l, h in zip(lo, hi, strict=True)]
        flat, inside = np.zeros((len(axes[0]), len(axes[1]), len(axes[2])), np.int32), None
        for d, n in enumerate(spec.grid):
            s = (np.float32(a[d, 0]) * axes[0])[:, None, None] + (np.float32(a[d, 1]) * axes[1])[None, :, None]
            cell = np.floor(s + (np.float32(a[d, 2]) * axes[2] + np.float32(b[d]))[None, None, :]).astype(np.int32)
            ok = (cell >= 0) & (cell < n)
            inside = ok if inside is None else inside & ok
            flat = flat * np.int32(n) + cell
        pos = np.flatnonzero(inside)
        i, rest = np.divmod(pos, flat.shape[1] * flat.shape[2])
        j, k = np.divmod(rest, flat.shape[2])
        window = ((i + lo[0]) * self.size[1] + (j + lo[1])) * self.size[2] + (k + lo[2])
        return window, flat.reshape(-1)[pos].astype(np.int64)

    # ------------------------------------------------------------------------------------------ reading
    def voxels(self, threshold: float = 0.0) -> MapVoxels:
        """The voxels with log-odds above `threshold` (occupied), in map coordinates."""
        if self.origin is None:
            return MapVoxels(np.zeros((0, 3), np.float32), np.zeros(0, np.uint8), np.zeros(0, np.float32))
        index = np.flatnonzero(self.logodds.reshape(-1) > threshold * SCALE)
        ijk = np.stack(np.unravel_index(index, self.config.size), axis=1)
        xyz = ((ijk + self.origin + 0.5) * self.config.voxel).astype(np.float32)
        p = 1.0 / (1.0 + np.exp(-self.logodds.reshape(-1)[index].astype(np.float32) / SCALE))
        vote = self.vote.reshape(-1)[index].astype(np.float32) / SCALE
        share = vote / (vote + self.config.hit)  # a single observed vote: one half
        return MapVoxels(xyz, self.label.reshape(-1)[index], (p * share).astype(np.float32))

    def dense(self, lower: np.ndarray, shape: tuple[int, int, int]) -> tuple[np.ndarray, np.ndarray]:
        """(labels uint8 `shape`: learning ids, 0 empty or unknown, IGNORE occupied without a class vote;
        known bool `shape`: any evidence) of the map voxels from map index `lower` on (outside the window:
        unknown)."""
        out, known = np.zeros(shape, np.uint8), np.zeros(shape, bool)
        if self.origin is None:
            return out, known
        start = np.asarray(lower, np.int64) - self.origin
        src = tuple(slice(max(s, 0), min(s + n, m)) for s, n, m in zip(start, shape, self.size, strict=True))
        dst = tuple(slice(sl.start - s, sl.stop - s) for sl, s in zip(src, start, strict=True))
        if all(sl.start < sl.stop for sl in src):
            label = np.where(self.label[src] > 0, self.label[src], IGNORE)
            out[dst] = np.where(self.logodds[src] > 0, label, 0)
            known[dst] = self.logodds[src] != 0
        return out, known
