"""A synthetic scene: ground, static solids, movers that follow paths, and the sensor's path."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from olsd_ros.synth.ground import GroundMap
from olsd_ros.synth.primitives import Primitives


@dataclass
class Path:
    """A planar polyline xy [S, 2] (m) with arc length s [S] and heading [S] (rad)."""

    xy: np.ndarray
    s: np.ndarray
    heading: np.ndarray

    @staticmethod
    def from_points(xy: np.ndarray) -> Path:
        seg = np.diff(xy, axis=0)
        s = np.r_[0.0, np.cumsum(np.linalg.norm(seg, axis=1))]
        head = np.arctan2(seg[:, 1], seg[:, 0])
        return Path(xy, s, np.unwrap(np.r_[head, head[-1]]))

    @property
    def length(self) -> float:
        return float(self.s[-1])

    def pose(self, s: np.ndarray | float, offset: np.ndarray | float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """World xy [..., 2] and heading [...] at arc length s, `offset` m to the left of the path."""
        s = np.clip(np.asarray(s, dtype=np.float64), 0.0, self.length)
        x = np.interp(s, self.s, self.xy[:, 0])
        y = np.interp(s, self.s, self.xy[:, 1])
        h = np.interp(s, self.s, self.heading)
        off = np.asarray(offset, dtype=np.float64)
        return np.stack([x - off * np.sin(h), y + off * np.cos(h)], axis=-1), h


@dataclass
class Mover:
    """Solids `body` (in the mover frame: x forward, z up from the ground) moving along `path` at
    `offset` m left of it, from arc length `s0` at `speed` m/s (negative: against the path)."""

    body: Primitives
    path: Path
    s0: float
    speed: float
    offset: float

    def placed(self, t: float) -> Primitives:
        xy, h = self.path.pose(self.s0 + self.speed * t, self.offset)
        yaw = float(h) + (np.pi if self.speed < 0 else 0.0)
        c, s = np.cos(yaw), np.sin(yaw)
        b = self.body
        center = b.center.copy()
        center[:, 0] = xy[0] + c * b.center[:, 0] - s * b.center[:, 1]
        center[:, 1] = xy[1] + s * b.center[:, 0] + c * b.center[:, 1]
        return Primitives(b.kind, center, b.size, b.yaw + yaw, b.label, b.instance, b.albedo, b.porosity)


@dataclass
class Scene:
    """Everything a frame needs. `ego` is the path the sensor's vehicle follows at `ego_offset`
    from `ego_s0` with `ego_speed` m/s; `mount` is the sensor height (m) above the ground."""

    ground: GroundMap
    static: Primitives
    movers: list[Mover] = field(default_factory=list)
    ego: Path | None = None
    ego_s0: float = 0.0
    ego_speed: float = 0.0
    ego_offset: float = 0.0
    mount: float = 1.73
    tilt: float = 0.0  # amplitude (rad) of the vehicle's pitch / roll sway
    bounce: float = 0.01  # amplitude (m) of the sensor's vertical bounce

    def solids(self, t: float) -> Primitives:
        """All solids at time t (s): the static ones and every mover in its pose at t."""
        return Primitives.concat([self.static] + [m.placed(t) for m in self.movers])

    def sensor_pose(self, t: float) -> np.ndarray:
        """float64 [4, 4]: the sensor (x forward, y left, z up) in the world at time t."""
        xy, h = self.ego.pose(self.ego_s0 + self.ego_speed * t, self.ego_offset)
        pitch = self.tilt * np.sin(1.3 * t + 0.4) * np.cos(0.37 * t)
        roll = 0.7 * self.tilt * np.sin(0.9 * t + 1.1)
        cy, sy = np.cos(h), np.sin(h)
        cp, sp = np.cos(pitch), np.sin(pitch)
        cr, sr = np.cos(roll), np.sin(roll)
        rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
        ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
        pose = np.eye(4)
        pose[:3, :3] = rz @ ry @ rx
        pose[:3, 3] = [xy[0], xy[1], self.mount + self.bounce * np.sin(7.0 * t)]
        return pose
