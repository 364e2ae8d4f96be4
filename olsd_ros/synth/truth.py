"""Ground truth of one frame: the scene's surfaces voxelized in that frame's SSC volume.

A voxel is a surface voxel when its 8 corners are neither all inside nor all outside the union
of the solids (the ground counts as solid below its surface). Its label is that of the inside
corner with the highest paint rank (small things beat large ones). Solids less than two voxels thick
are painted by one of two rules, so that poles, fences and sign plates are never lost between corners:
"widened" (the default) widens them to 0.72 voxel (half extent) and marks every voxel one of whose corners
they reach (a 0.2 m pole: 5.3 voxels per layer on average); "overlap" marks the voxels the solid itself
passes through (sampled 4 x 4 x 4 per voxel, the solid widened to 0.15 voxel only so that the samples
cannot step over it: 2-4 voxels per layer, as thin as the real sample's accumulated scans paint poles).
"""

from __future__ import annotations

import numpy as np

from olsd_ros.grid.voxelize import linear_index, voxel_indices
from olsd_ros.spec import SceneSpec
from olsd_ros.synth.primitives import BOX, Primitives, inside, to_local
from olsd_ros.synth.scene import Scene

GROUND_EPS = 1e-3  # m; a corner exactly on the ground surface counts as below it
THIN_RULES = ("widened", "overlap")
OVERLAP_SAMPLES = 4  # sub-samples per voxel and axis of the overlap rule
OVERLAP_MIN_HALF = 0.15  # voxels; the overlap rule's widening, under the sample spacing of 0.25 voxel

# paint ranks, low to high: later entries win where solids touch
KITTI_RANKS = (
    72, 49, 48, 44, 40, 60,  # ground
    50, 51, 70, 71,  # structures, vegetation
    18, 20, 10, 258, 259, 252, 11, 30, 254, 31, 253, 80, 81,  # things
)
INDOOR_RANKS = (1, 3, 2, 5, 4, 9, 8, 10, 11, 6, 7, 12)  # floor, ceiling, wall, window, door, furniture


def rank_tables(indoor: bool) -> tuple[np.ndarray, np.ndarray]:
    """raw id -> rank (uint8 [65536]) and rank -> raw id (uint16 [256]) for one taxonomy."""
    to_rank = np.zeros(65536, dtype=np.uint8)
    to_raw = np.zeros(256, dtype=np.uint16)
    for r, raw in enumerate(INDOOR_RANKS if indoor else KITTI_RANKS, start=1):
        to_rank[raw] = r
        to_raw[r] = raw
    return to_rank, to_raw


def _thin(solids: Primitives, voxel: float) -> np.ndarray:
    """bool [P]: solids less than two voxels thick somewhere."""
    return np.where(solids.kind == BOX, solids.size.min(axis=1), solids.size[:, :2].min(axis=1)) < voxel


def _paint(ranks: np.ndarray, axes: list[np.ndarray], solids: Primitives, chosen: np.ndarray, pose: np.ndarray,
           spec: SceneSpec, to_rank: np.ndarray, min_half: float, samples: int = 1) -> None:
    """Paint the chosen solids (widened to min_half m, low ranks first) into ranks [*shape] in place. With
    samples 1 a cell is painted where its point (axes: one coordinate per cell and axis) is inside; with n > 1
    where any of its n x n x n sub-samples, which fill the cell from its point on, is inside."""
    rot, origin = pose[:3, :3], pose[:3, 3]
    offsets = (np.arange(samples) + 0.5) / samples * spec.voxel_size if samples > 1 else np.zeros(1)
    off = np.stack(np.meshgrid(offsets, offsets, offsets, indexing="ij"), -1).reshape(-1, 3)
    lo_w, hi_w = solids.world_aabb()
    for p in np.nonzero(chosen)[0][np.argsort(to_rank[solids.label[chosen]], kind="stable")]:
        box_w = np.stack(np.meshgrid(*zip(lo_w[p] - min_half, hi_w[p] + min_half, strict=True), indexing="ij"),
                         -1).reshape(-1, 3)
        box_s = (box_w - origin) @ rot
        lo = np.floor((box_s.min(0) - spec.lower) / spec.voxel_size).astype(int)
        hi = np.ceil((box_s.max(0) - spec.lower) / spec.voxel_size).astype(int) + 1
        lo, hi = np.maximum(lo, 0), np.minimum(hi, ranks.shape)
        if (hi <= lo).any():
            continue
        cell = np.stack(np.meshgrid(*(axes[a][lo[a]:hi[a]] for a in range(3)), indexing="ij"), -1)
        sub = cell[..., None, :] + off
        local = to_local(sub.reshape(-1, 3) @ rot.T + origin, solids.center[p], float(solids.yaw[p]))
        size = solids.size[p]
        size = np.maximum(size, min_half) if solids.kind[p] == BOX else np.r_[np.maximum(size[:2], min_half), size[2]]
        hit = inside(int(solids.kind[p]), size, local).reshape(sub.shape[:4]).any(axis=-1)
        ranks[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]][hit] = to_rank[solids.label[p]]


def corner_ranks(scene: Scene, solids: Primitives, pose: np.ndarray, spec: SceneSpec, to_rank: np.ndarray,
                 thin: bool) -> np.ndarray:
    """uint8 [X+1, Y+1, Z+1]: paint rank at each voxel corner (0 = free) of the ground and the thick
    solids (thin=False), or of the thin solids only, widened to 0.72 voxel (thin=True)."""
    shape = tuple(g + 1 for g in spec.grid)
    axes = [spec.lower[a] + np.arange(shape[a]) * spec.voxel_size for a in range(3)]
    ranks = np.zeros(shape, dtype=np.uint8)
    if not thin:
        rot, origin = pose[:3, :3], pose[:3, 3]
        world = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3) @ rot.T + origin
        below = world[:, 2] < scene.ground.height_at(world[:, :2]) + GROUND_EPS
        ranks = np.where(below, to_rank[scene.ground.label_at(world[:, :2])], 0).astype(np.uint8).reshape(shape)
        del world, below
    _paint(ranks, axes, solids, _thin(solids, spec.voxel_size) == thin, pose, spec, to_rank,
           0.72 * spec.voxel_size if thin else 0.0)
    return ranks


def overlap_ranks(solids: Primitives, pose: np.ndarray, spec: SceneSpec, to_rank: np.ndarray) -> np.ndarray:
    """uint8 [X, Y, Z]: paint rank of the thin solids in each voxel they pass through (0 = none)."""
    axes = [spec.lower[a] + np.arange(spec.grid[a]) * spec.voxel_size for a in range(3)]
    ranks = np.zeros(tuple(spec.grid), dtype=np.uint8)
    _paint(ranks, axes, solids, _thin(solids, spec.voxel_size), pose, spec, to_rank,
           OVERLAP_MIN_HALF * spec.voxel_size, OVERLAP_SAMPLES)
    return ranks


def _corners(ranks: np.ndarray) -> list[np.ndarray]:
    x, y, z = (n - 1 for n in ranks.shape)
    return [ranks[i:x + i, j:y + j, k:z + k] for i in (0, 1) for j in (0, 1) for k in (0, 1)]


def surface_labels(ranks: np.ndarray, thin_voxels: np.ndarray) -> np.ndarray:
    """uint8 [X, Y, Z] ranks: the max corner rank of each voxel whose corners are mixed, raised to
    thin_voxels [X, Y, Z], the rank of the thin solids in each voxel."""
    corners = _corners(ranks)
    surface = np.where(np.minimum.reduce(corners) == 0, np.maximum.reduce(corners), 0)
    return np.maximum(surface, thin_voxels).astype(np.uint8)


def thin_voxel_ranks(scene: Scene, solids: Primitives, pose: np.ndarray, spec: SceneSpec, to_rank: np.ndarray,
                     rule: str) -> np.ndarray:
    """uint8 [X, Y, Z]: the thin solids' rank per voxel by one of THIN_RULES (module docstring)."""
    if rule == "overlap":
        return overlap_ranks(solids, pose, spec, to_rank)
    if rule == "widened":
        return np.maximum.reduce(_corners(corner_ranks(scene, solids, pose, spec, to_rank, True)))
    raise ValueError(f"thin-solid rule must be one of {THIN_RULES}, got {rule!r}")


def frame_truth(scene: Scene, t: float, spec: SceneSpec, points: np.ndarray, labels: np.ndarray,
                indoor: bool = False, thin_rule: str = "widened") -> tuple[np.ndarray, float]:
    """Ground truth of the frame at time t: uint16 [X, Y, Z] raw ids (0 = empty), and the share of
    the voxels hit by the frame's scan (points [N, >=3] in the sensor frame, raw labels [N]) that the
    surfaces alone already hold. Hit voxels are then added, labelled by the majority of their points."""
    to_rank, to_raw = rank_tables(indoor)
    solids, pose = scene.solids(t), scene.sensor_pose(t)
    surf = surface_labels(corner_ranks(scene, solids, pose, spec, to_rank, False),
                          thin_voxel_ranks(scene, solids, pose, spec, to_rank, thin_rule)).reshape(-1)
    idx, keep = voxel_indices(points, spec)
    lin = linear_index(idx, spec.grid)
    covered = float((surf[np.unique(lin)] > 0).mean()) if len(lin) else 1.0
    rank = to_rank[np.asarray(labels)[keep] & 0xFFFF].astype(np.int64)
    keys, counts = np.unique(lin * 256 + rank, return_counts=True)
    vox, rk = keys // 256, keys % 256
    order = np.lexsort((-rk, -counts, vox))  # per voxel: most points first, then the higher rank
    vox, rk = vox[order], rk[order]
    first = np.r_[True, vox[1:] != vox[:-1]] if len(vox) else np.zeros(0, bool)
    surf[vox[first]] = rk[first]
    return to_raw[surf].reshape(spec.grid), covered
