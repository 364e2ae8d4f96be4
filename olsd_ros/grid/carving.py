"""Tri-state visibility {unknown, free, occupied} by ray carving from the sensor origin.

Each finite point casts a ray from the sensor (0, 0, 0) to its hit; voxels the ray passes
through before the hit voxel are free, hit voxels are occupied, the rest unknown. Rays are
sampled at `step` (default half a voxel) only where they cross the volume, in chunks.
`projective_free_space` is the fast fine-level variant used online: a voxel is free when its centre lies in
front of the nearest return of its angular bin of a range image (the projective test of TSDF mappers), by more
than a margin (`MARGINS`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from olsd_ros.grid.clean import usable
from olsd_ros.grid.voxelize import block_any, block_max, check_points, linear_index, occupancy
from olsd_ros.spec import SceneSpec, get_spec

UNKNOWN, FREE, OCCUPIED = 0, 1, 2


def _ray_box_interval(dirs: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit distance along unit rays from the origin through the box (slab method)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / dirs
        t_a, t_b = lower * inv, upper * inv
    t_near = np.nan_to_num(np.minimum(t_a, t_b), nan=-np.inf)
    t_far = np.nan_to_num(np.maximum(t_a, t_b), nan=np.inf)
    return np.maximum(t_near.max(axis=1), 0.0), t_far.min(axis=1)


def free_space(points: np.ndarray, spec: SceneSpec, max_range: float = 80.0, step: float | None = None,
               chunk: int = 4_000_000, voxel_version: str = "1.1",
               factor: tuple[int, int, int] = (1, 1, 1)) -> np.ndarray:
    """bool [X/fx, Y/fy, Z/fz]: cells of `factor` voxels (default: voxels) crossed by at least one ray before its
    hit (hit cells not excluded)."""
    xyz = check_points(points)
    xyz = xyz[usable(xyz, max_range)]
    rng = np.linalg.norm(xyz, axis=1)
    dirs = xyz / rng[:, None]
    step = spec.voxel_size * 0.5 if step is None else step
    shift = spec.voxel_size if voxel_version == "1.0" else 0.0
    lower = spec.lower - np.array([0.0, 0.0, shift])
    t0, t1 = _ray_box_interval(dirs, lower, spec.upper - np.array([0.0, 0.0, shift]))
    t1 = np.minimum(t1, rng - spec.voxel_size * 0.5)  # stop short of the hit itself
    n = np.maximum(np.ceil((t1 - t0) / step), 0).astype(np.int64)
    rays = np.nonzero(n)[0]
    cell = spec.voxel_size * np.asarray(factor, dtype=np.float64)
    shape = tuple(g // f for g, f in zip(spec.grid, factor, strict=True))
    free = np.zeros(int(np.prod(shape)), dtype=bool)
    grid = np.asarray(shape)
    ends = np.cumsum(n[rays])
    start = 0
    while start < len(rays):
        stop = int(np.searchsorted(ends, (ends[start - 1] if start else 0) + chunk, side="right"))
        stop = max(stop, start + 1)
        sel = rays[start:stop]
        counts = n[sel]
        ray_of = np.repeat(sel, counts)
        offset = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        t = t0[ray_of] + (offset + 0.5) * step
        pos = dirs[ray_of] * t[:, None]
        idx = np.floor((pos - lower) / cell).astype(np.int64)
        inside = ((idx >= 0) & (idx < grid)).all(axis=1)
        free[linear_index(idx[inside], shape)] = True
        start = stop
    return free.reshape(shape)


def tri_state(points: np.ndarray, spec: SceneSpec, max_range: float = 80.0,
              voxel_version: str = "1.1") -> np.ndarray:
    """uint8 [X, Y, Z] in {UNKNOWN, FREE, OCCUPIED} at the fine level."""
    occ = occupancy(points, spec, voxel_version)
    state = np.where(free_space(points, spec, max_range, voxel_version=voxel_version), FREE, UNKNOWN)
    state[occ] = OCCUPIED
    return state.astype(np.uint8)


def coarse_tri_state(fine_state: np.ndarray, spec: SceneSpec) -> np.ndarray:
    """uint8 [32, 32, 16]: OCCUPIED if any voxel of the cell is hit, else FREE if a ray crossed it (the block
    maximum, since UNKNOWN < FREE < OCCUPIED)."""
    return block_max(np.asarray(fine_state, dtype=np.uint8), spec.coarse_factor)


def coarse_tri_state_of_scan(points: np.ndarray, spec: SceneSpec, max_range: float = 80.0,
                             voxel_version: str = "1.1") -> np.ndarray:
    """uint8 [32, 32, 16] coarse tri-state of a scan, carved at the coarse level (online use, ~10x faster).

    The rules of `coarse_tri_state(tri_state(...))` with two approximations: one ray per distinct hit voxel (to
    its centre; points anywhere, binned on the voxel lattice) and samples every half of the smallest coarse cell
    edge instead of every half voxel. OCCUPIED cells are identical; on real and synthetic kitti and indoor scans
    99.0-99.6% of all cells agree (the rest FREE <-> UNKNOWN at the carved region's border).
    """
    xyz = check_points(points)
    xyz = xyz[np.isfinite(xyz).all(axis=1)]
    occ = block_any(occupancy(xyz, spec, voxel_version), spec.coarse_factor)
    keys = np.unique(np.floor(xyz / spec.voxel_size).astype(np.int64), axis=0)
    centres = (keys + 0.5) * spec.voxel_size
    step = 0.5 * spec.voxel_size * min(spec.coarse_factor)
    free = free_space(centres, spec, max_range, step, voxel_version=voxel_version, factor=spec.coarse_factor)
    return np.where(occ, OCCUPIED, np.where(free, FREE, UNKNOWN)).astype(np.uint8)


AZIMUTH_RES_DEG, ELEVATION_RES_DEG = 0.4, 0.4
MARGINS = ("voxel", "grazing")
"""How far in front of the nearest return a voxel centre must lie to be carved. `voxel`: half a voxel diagonal.
`grazing`: half a voxel diagonal over the sine of the voxel's depression below the sensor's horizon (at most
1 / MIN_GRAZING_SINE times it), so that a ray that meets flat ground at a grazing angle does not carve the
voxels holding that ground in front of its return (a voxel centre d metres in front of the return lies
d sin(depression) above the ground there). For a sensor mounted low over uneven ground: on the held-out 32-ring
yards `voxel` carves 15.8% of the truth's occupied voxels (29.0% of yard 00), `grazing` 1.1%, keeping 23.0% of
the truth's free voxels carved against 29.2% (`olsd carving`); on kitti streets 0.8% / 0.3%."""
MIN_GRAZING_SINE = 0.02


def _voxel_polar(spec: SceneSpec, az_res: float, el_res: float,
                 margin: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Flat range-image bin (int64 [X*Y*Z]), range (float32, m) and carving margin (float32, m: a scalar, or one
    per voxel) of every voxel centre, and the bin count."""
    if margin not in MARGINS:
        raise ValueError(f"carving margin {margin!r}: choose one of {', '.join(MARGINS)}")
    return _voxel_polar_of(spec.name, az_res, el_res, margin)


@lru_cache(maxsize=4)
def _voxel_polar_of(name: str, az_res: float, el_res: float,
                    margin: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    spec = get_spec(name)
    axes = [spec.lower[i] + (np.arange(spec.grid[i]) + 0.5) * spec.voxel_size for i in range(3)]
    x, y, z = (a.ravel() for a in np.meshgrid(*axes, indexing="ij"))
    bins, n = _polar_bins(np.stack([x, y, z], axis=1), az_res, el_res)
    ranges = np.sqrt(x * x + y * y + z * z)
    half_diagonal = np.float32(spec.voxel_size * np.sqrt(3.0) / 2.0)
    if margin == "grazing":
        sine = np.clip(-z / np.maximum(ranges, 1e-6), MIN_GRAZING_SINE, 1.0)
        half_diagonal = np.where(z < 0, half_diagonal / sine, half_diagonal).astype(np.float32)
    return bins, ranges.astype(np.float32), half_diagonal, n


def _polar_bins(xyz: np.ndarray, az_res: float, el_res: float) -> tuple[np.ndarray, int]:
    """Flat bin index (int64 [N]) of directions in an azimuth x elevation image of `*_res` degrees, bin count."""
    n_az, n_el = int(np.ceil(360.0 / az_res)), int(np.ceil(180.0 / el_res))
    az = np.degrees(np.arctan2(xyz[:, 1], xyz[:, 0])) + 180.0
    el = np.degrees(np.arctan2(xyz[:, 2], np.hypot(xyz[:, 0], xyz[:, 1]))) + 90.0
    ia = np.minimum((az / az_res).astype(np.int64), n_az - 1)
    ie = np.minimum((el / el_res).astype(np.int64), n_el - 1)
    return ie * n_az + ia, n_az * n_el


def _range_image(points: np.ndarray, max_range: float, az_res: float, el_res: float) -> np.ndarray:
    """float32 [elevation bins, azimuth bins]: the nearest return (m) of each bin, inf where none."""
    xyz = check_points(points)
    xyz = xyz[usable(xyz, max_range)]
    hit_bins, n = _polar_bins(xyz, az_res, el_res)
    nearest = np.full(n, np.inf, dtype=np.float32)
    np.minimum.at(nearest, hit_bins, np.linalg.norm(xyz, axis=1).astype(np.float32))
    return nearest.reshape(-1, int(np.ceil(360.0 / az_res)))


def _carved(image: np.ndarray, spec: SceneSpec, reach: int, az_res: float, el_res: float,
            margin: str = "voxel") -> np.ndarray:
    """bool [X, Y, Z] free voxels of a range image (see `projective_free_space`)."""
    bins, ranges, margins, _ = _voxel_polar(spec, float(az_res), float(el_res), margin)
    limit = _neighbour_min(image, reach).ravel()
    limit[~np.isfinite(image.ravel())] = -np.inf  # no return in the bin itself: nothing carved
    return (ranges < limit[bins] - margins).reshape(spec.grid)


def projective_free_space(points: np.ndarray, spec: SceneSpec, max_range: float = 80.0,
                          az_res: float = AZIMUTH_RES_DEG, el_res: float = ELEVATION_RES_DEG,
                          reach: int = 1, margin: str = "voxel") -> np.ndarray:
    """bool [X, Y, Z]: voxels whose centre lies more than `margin` (MARGINS; default half a voxel diagonal) in
    front of the nearest return of its (az_res x el_res degree) range-image bin and of the bins within `reach`
    of it; bins without a return carve nothing. Hit voxels may be free here (thin structures seen past): callers
    give hits precedence."""
    return _carved(_range_image(points, max_range, az_res, el_res), spec, reach, az_res, el_res, margin)


def _neighbour_min(image: np.ndarray, reach: int) -> np.ndarray:
    """Min of each bin of a range image [elevation, azimuth] (inf = no return) over the bins within `reach` in
    elevation and azimuth (azimuth wraps): a voxel is free only in front of every return around its direction,
    so the ground between two rings, which a grazing ray to the farther ring passes just above, stays unknown."""
    out = image.copy()
    for de in range(-reach, reach + 1):
        shifted = np.full_like(image, np.inf)
        if de >= 0:
            shifted[de:] = image[: image.shape[0] - de]
        else:
            shifted[:de] = image[-de:]
        for da in range(-reach, reach + 1):
            np.minimum(out, np.roll(shifted, da, axis=1), out=out)
    return out


def fine_tri_states(points: np.ndarray, spec: SceneSpec, max_range: float = 80.0, reaches: tuple[int, ...] = (1,),
                    occupied: np.ndarray | None = None, margin: str = "voxel") -> list[np.ndarray]:
    """`fine_tri_state` for each neighbour reach of `reaches`, from one range image and one voxelization;
    occupied: the scan's hit voxels bool [X, Y, Z] if already voxelized; margin: of MARGINS."""
    occ = occupancy(points, spec) if occupied is None else occupied
    image = _range_image(points, max_range, AZIMUTH_RES_DEG, ELEVATION_RES_DEG)
    states = []
    for reach in reaches:
        state = _carved(image, spec, reach, AZIMUTH_RES_DEG, ELEVATION_RES_DEG, margin).astype(np.uint8)  # FREE = 1
        state[occ] = OCCUPIED
        states.append(state)
    return states


def fine_tri_state(points: np.ndarray, spec: SceneSpec, max_range: float = 80.0, reach: int = 1,
                   margin: str = "voxel") -> np.ndarray:
    """uint8 [X, Y, Z] {UNKNOWN, FREE, OCCUPIED}: hits, then projective free space (online, ~20x faster than
    `tri_state`; with reach 1, 0.2% of the carved voxels are occupied in synthetic ground truth, 2.8% with
    reach 0, 5.9% for `tri_state`'s ray traversal, which carves the ground between rings at grazing angles)."""
    return fine_tri_states(points, spec, max_range, (reach,), margin=margin)[0]
