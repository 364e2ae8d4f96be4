"""The fusion loop shared by the node and `olsd eval --fused`: per scan, the pose gate, then the fused map,
with counters of what was fused, skipped and why."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field, replace

import numpy as np

from olsd_ros.fusion.pose_gate import FUSE, RESET, SKIP, PoseGate, Verdict
from olsd_ros.fusion.voxel_map import FusedMap, FusionConfig, MapVoxels
from olsd_ros.spec import SceneSpec

NO_POSE = "no pose"


@dataclass(frozen=True)
class MapperStats:
    """Scans fused, skipped for want of a pose, skipped by the gate, map resets by the gate; the last reason
    a scan was not fused as is; the last integration's cost (ms)."""

    fused: int = 0
    no_pose: int = 0
    skipped: int = 0
    resets: int = 0
    last_issue: str = ""
    last_ms: float = 0.0
    ms: list[float] = field(default_factory=list)


class Mapper:
    """A FusedMap behind a PoseGate, safe to feed from one thread and read from another."""

    def __init__(self, spec: SceneSpec, config: FusionConfig | None = None, gate: PoseGate | None = None) -> None:
        self.map = FusedMap(spec, config)
        self.gate = gate or PoseGate()
        self.stats = MapperStats()
        self.version = 0  # bumped at every change, so a publisher can tell whether there is anything new
        self._lock = threading.Lock()

    def reset(self) -> None:
        with self._lock:
            self.map.reset()
            self.gate.reset()
            self.stats, self.version = MapperStats(), self.version + 1

    def add(self, grid: np.ndarray, visibility: np.ndarray | None, stamp_ns: int, pose: np.ndarray | None,
            confidence: np.ndarray | None = None, why_no_pose: str = "") -> Verdict:
        """Fuse one completion (see FusedMap.integrate) taken at `stamp_ns` with sensor pose `pose` in the map
        frame; pose None: counted as NO_POSE with `why_no_pose`. Returns what was done."""
        with self._lock:
            if pose is None:
                verdict = Verdict(SKIP, f"{NO_POSE}: {why_no_pose}")
                self.stats = replace(self.stats, no_pose=self.stats.no_pose + 1, last_issue=verdict.reason)
                return verdict
            verdict = self.gate.check(stamp_ns, pose)
            if verdict.action == SKIP:
                self.stats = replace(self.stats, skipped=self.stats.skipped + 1, last_issue=verdict.reason)
                return verdict
            if verdict.action == RESET:
                self.map.reset()
                self.stats = replace(self.stats, resets=self.stats.resets + 1, last_issue=verdict.reason)
            t0 = time.perf_counter()
            self.map.integrate(grid, visibility, pose, confidence)
            ms = (time.perf_counter() - t0) * 1e3
            self.gate.accept(stamp_ns, pose)
            self.stats = replace(self.stats, fused=self.stats.fused + 1, last_ms=ms, ms=[*self.stats.ms[-99:], ms])
            self.version += 1
            return verdict if verdict.action == RESET else Verdict(FUSE)

    def voxels(self) -> tuple[MapVoxels, int]:
        """The occupied voxels now and the version they belong to."""
        with self._lock:
            return self.map.voxels(), self.version
