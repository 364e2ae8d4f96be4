"""The one clean-up of a scan before voxelization, used by every path (node, pipeline, eval, baselines, carving).

A point is kept when its x, y, z are finite, its range is above MIN_RANGE (drivers report a missing return as
the origin) and the optional `min_range` (the robot's own body and mast), at most `max_range` (<= 0 or inf: no
limit), and its z lies within the optional `z_limits`.
A scan with nothing left is refused with a ScanError whose `reason` says why, so the node can count it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olsd_ros.errors import DataFormatError
from olsd_ros.grid.voxelize import check_points

MIN_RANGE = 1e-3
"""m: returns closer than this are no returns (the origin placeholder of organised clouds)."""

EMPTY, NON_FINITE, OUT_OF_RANGE = "empty", "non_finite", "out_of_range"


class ScanError(DataFormatError):
    """A scan with no usable point; `reason` is EMPTY, NON_FINITE or OUT_OF_RANGE."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class CleanPoints:
    """xyz float64 [M, 3] the kept points; keep bool [N] which input points they are; the counts dropped."""

    xyz: np.ndarray
    keep: np.ndarray
    non_finite: int
    out_of_range: int

    def notes(self) -> list[str]:
        """What was dropped, for a result's notes (nothing when all points were kept)."""
        out = []
        if self.non_finite:
            out.append(f"dropped {self.non_finite} non-finite points")
        if self.out_of_range:
            out.append(f"dropped {self.out_of_range} points beyond max_range, within min_range or at the sensor")
        return out


def range_limit(max_range: float) -> float:
    """The range limit (m) of a max_range setting: <= 0 means no limit (inf)."""
    return float(max_range) if max_range > 0 else np.inf


def usable(xyz: np.ndarray, max_range: float = 80.0, min_range: float = 0.0) -> np.ndarray:
    """bool [N]: rows of xyz float [N, 3] that are finite with max(MIN_RANGE, min_range) < range <= max_range
    (<= 0: no limit)."""
    finite = np.isfinite(xyz).all(axis=1)
    rng = np.linalg.norm(np.where(finite[:, None], xyz, 0.0), axis=1)
    return finite & (rng > max(MIN_RANGE, min_range)) & (rng <= range_limit(max_range))


def clean_points(points: np.ndarray, max_range: float = 80.0, z_limits: tuple[float, float] | None = None,
                 source: str = "points", min_range: float = 0.0) -> CleanPoints:
    """Keep the finite points [N, >=3] (sensor frame, m) with max(MIN_RANGE, min_range) < range <= max_range and
    z in z_limits.

    ScanError (a DataFormatError) when the scan is empty or nothing is left; DataFormatError for a malformed
    array.
    """
    xyz = check_points(points, source)
    if len(xyz) == 0:
        raise ScanError(EMPTY, f"{source}: the scan has no points")
    finite = np.isfinite(xyz).all(axis=1)
    if not finite.any():
        raise ScanError(NON_FINITE, f"{source}: all {len(xyz)} points have NaN or infinite coordinates")
    keep = usable(xyz, max_range, min_range)
    if z_limits is not None:
        keep &= (xyz[:, 2] >= z_limits[0]) & (xyz[:, 2] <= z_limits[1])
    if not keep.any():
        near = f", within min_range {min_range} m" if min_range > 0 else ""
        raise ScanError(OUT_OF_RANGE, f"{source}: all {int(finite.sum())} finite points lie beyond max_range "
                                      f"{max_range} m{near}, at the sensor"
                                      + (f" or outside z {z_limits} m" if z_limits else ""))
    non_finite = int((~finite).sum())
    return CleanPoints(xyz[keep], keep, non_finite, int(len(xyz) - non_finite - keep.sum()))
