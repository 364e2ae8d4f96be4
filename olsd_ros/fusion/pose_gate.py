"""Which scans may be fused: a pose that is not a rigid transform, goes back in time or jumps further than the
robot can drive must not corrupt the map. The gate says what to do with each scan and why."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FUSE, SKIP, RESET = "fuse", "skip", "reset"


@dataclass(frozen=True)
class Verdict:
    """action: FUSE, SKIP (leave the map as it is) or RESET (clear the map, then fuse this scan); reason: why
    (empty for FUSE)."""

    action: str
    reason: str = ""


def rigid(pose: np.ndarray, tol: float = 1e-3) -> bool:
    """True for a finite 4x4 matrix whose rotation block is orthonormal with determinant +1."""
    pose = np.asarray(pose, dtype=np.float64)
    if pose.shape != (4, 4) or not np.isfinite(pose).all():
        return False
    r = pose[:3, :3]
    return bool(np.allclose(r.T @ r, np.eye(3), atol=tol) and abs(np.linalg.det(r) - 1) < tol
                and np.allclose(pose[3], (0, 0, 0, 1), atol=tol))


class PoseGate:
    """Keeps the last fused (stamp, pose); `check` judges the next scan. A jump beyond `max_speed` m/s over
    the time since the last fused scan (plus `slack_m`) is a teleport (relocalisation, a new bag): RESET.
    A stamp at or before the last fused one: SKIP."""

    def __init__(self, max_speed: float = 40.0, slack_m: float = 2.0) -> None:
        self.max_speed, self.slack_m = max_speed, slack_m
        self.last: tuple[int, np.ndarray] | None = None

    def reset(self) -> None:
        self.last = None

    def check(self, stamp_ns: int, pose: np.ndarray) -> Verdict:
        if not rigid(pose):
            return Verdict(SKIP, "the pose is not a rigid transform (non-finite, scaled or sheared rotation)")
        if self.last is None:
            return Verdict(FUSE)
        last_ns, last_pose = self.last
        if stamp_ns <= last_ns:
            return Verdict(SKIP, f"the scan's stamp is {(last_ns - stamp_ns) / 1e9:.3f} s before the last fused "
                                 "scan (time went backwards: a bag replayed again or a clock jump)")
        dt = (stamp_ns - last_ns) / 1e9
        jump = float(np.linalg.norm(np.asarray(pose)[:3, 3] - last_pose[:3, 3]))
        if jump > self.max_speed * dt + self.slack_m:
            return Verdict(RESET, f"the sensor moved {jump:.1f} m in {dt:.2f} s (over {self.max_speed:g} m/s): "
                                  "a teleport or relocalisation; the map was cleared")
        return Verdict(FUSE)

    def accept(self, stamp_ns: int, pose: np.ndarray) -> None:
        """Record a fused scan."""
        self.last = (int(stamp_ns), np.array(pose, dtype=np.float64))
