"""A bounded, time-ordered buffer of sensor poses (from odometry messages) with interpolation at a scan's stamp.

Rotation slerped, translation linear (olsd_ros.transforms). A stamp outside the buffered span, or between two poses
further apart in time than `max_gap_s`, has no pose (the scan is not fused): extrapolating odometry is how
maps smear.
"""

from __future__ import annotations

from bisect import bisect_left
from collections import deque

import numpy as np

from olsd_ros.transforms import interpolate_pose


class PoseBuffer:
    """Poses by stamp (ns), at most `capacity` kept (the oldest dropped); out-of-order stamps are inserted."""

    def __init__(self, capacity: int = 2000, max_gap_s: float = 0.5) -> None:
        self.capacity, self.max_gap_ns = capacity, int(max_gap_s * 1e9)
        self.stamps: deque[int] = deque()
        self.poses: deque[np.ndarray] = deque()

    def __len__(self) -> int:
        return len(self.stamps)

    def clear(self) -> None:
        self.stamps.clear()
        self.poses.clear()

    def add(self, stamp_ns: int, pose: np.ndarray) -> None:
        at = bisect_left(self.stamps, stamp_ns)
        if at < len(self.stamps) and self.stamps[at] == stamp_ns:
            self.poses[at] = np.asarray(pose, dtype=np.float64)
            return
        self.stamps.insert(at, int(stamp_ns))
        self.poses.insert(at, np.asarray(pose, dtype=np.float64))
        while len(self.stamps) > self.capacity:
            self.stamps.popleft()
            self.poses.popleft()

    def pose_at(self, stamp_ns: int) -> tuple[np.ndarray | None, str]:
        """(pose [4, 4], "") at `stamp_ns`, or (None, why not)."""
        if not self.stamps:
            return None, "no odometry received yet"
        at = bisect_left(self.stamps, stamp_ns)
        if at < len(self.stamps) and self.stamps[at] == stamp_ns:
            return self.poses[at].copy(), ""
        if at == 0 or at == len(self.stamps):
            first, last = self.stamps[0] / 1e9, self.stamps[-1] / 1e9
            return None, (f"the scan's stamp {stamp_ns / 1e9:.3f} s is outside the odometry received "
                          f"({first:.3f}..{last:.3f} s)")
        t0, t1 = self.stamps[at - 1], self.stamps[at]
        if t1 - t0 > self.max_gap_ns:
            return None, (f"odometry has a gap of {(t1 - t0) / 1e9:.2f} s around the scan "
                          f"(over {self.max_gap_ns / 1e9:g} s)")
        return interpolate_pose(self.poses[at - 1], self.poses[at], (stamp_ns - t0) / (t1 - t0)), ""
