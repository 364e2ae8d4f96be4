"""Synthesize SemanticKITTI-format sequences: scans, point labels, ground-truth voxels, poses, calib, times.

A sequence is written into a hidden `.NN.partial-*` folder beside its final name and renamed to
`NN` only once complete, so a crash never leaves a folder that looks like a finished sequence.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.atomic import atomic_dir
from olsd_ros.data.sequence import write_sequence_meta
from olsd_ros.errors import OlsdError
from olsd_ros.grid.voxelize import occupancy
from olsd_ros.spec import get_spec
from olsd_ros.synth.lidar import LidarConfig, Scan, cast, hdl64e, indoor_lidar
from olsd_ros.synth.room import room_scene
from olsd_ros.synth.scene import Scene
from olsd_ros.synth.street import street_scene
from olsd_ros.synth.truth import THIN_RULES, frame_truth
from olsd_ros.synth.visibility import WorldObserved, frame_visibility
from olsd_ros.synth.yard import yard_scene

HZ = 10.0


class SynthError(OlsdError, ValueError):
    """Bad synthesis arguments, or an output folder that is already taken."""


def velo_to_cam() -> np.ndarray:
    """A KITTI-like Tr (velodyne -> camera, 4x4): the axis swap (x fwd, y left, z up -> z fwd, x right,
    y down), a few milliradians of misalignment and a ~0.3 m offset, close to KITTI's own calibration."""
    swap = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
    ax, ay, az = 0.0072, -0.0081, 0.0004
    rx = np.array([[1, 0, 0], [0, np.cos(ax), -np.sin(ax)], [0, np.sin(ax), np.cos(ax)]])
    ry = np.array([[np.cos(ay), 0, np.sin(ay)], [0, 1, 0], [-np.sin(ay), 0, np.cos(ay)]])
    rz = np.array([[np.cos(az), -np.sin(az), 0], [np.sin(az), np.cos(az), 0], [0, 0, 1]])
    tr = np.eye(4)
    tr[:3, :3] = swap @ rz @ ry @ rx
    tr[:3, 3] = [-0.012, -0.054, -0.292]
    return tr


@dataclass(frozen=True)
class SynthOptions:
    """preset: kitti or indoor; frames per sequence; gt_every: a ground-truth frame every n frames;
    lidar: sensor (None = the preset's: HDL-64E-like outdoor, 32 beams indoor); residential: the share of
    kitti streets drawn as residential ones (street.py; 0 writes the streets of before); yard: the share of
    kitti scenes drawn as yards crossed by a small robot (yard.py; drawn first, 0: no draw); thin_truth: how
    the ground truth paints solids less than two voxels thick (truth.py: widened or overlap)."""

    preset: str = "kitti"
    frames: int = 50
    gt_every: int = 5
    lidar: LidarConfig | None = None
    residential: float = 0.0
    yard: float = 0.0
    thin_truth: str = "widened"

    def check(self) -> None:
        get_spec(self.preset)
        if self.frames < 1:
            raise SynthError(f"frames must be >= 1, got {self.frames}")
        if self.gt_every < 1:
            raise SynthError(f"gt_every must be >= 1, got {self.gt_every}")
        if not 0.0 <= self.residential <= 1.0:
            raise SynthError(f"residential is a share of the streets, in 0..1; got {self.residential}")
        if not 0.0 <= self.yard <= 1.0:
            raise SynthError(f"yard is a share of the scenes, in 0..1; got {self.yard}")
        if (self.residential > 0.0 or self.yard > 0.0) and self.preset == "indoor":
            raise SynthError("residential streets and yards are kitti-preset options; the indoor preset has rooms")
        if self.thin_truth not in THIN_RULES:
            raise SynthError(f"thin_truth must be one of {', '.join(THIN_RULES)}; got {self.thin_truth!r}")

    @property
    def sensor(self) -> LidarConfig:
        if self.lidar is not None:
            return self.lidar
        return indoor_lidar() if self.preset == "indoor" else hdl64e()


def frame_times(frames: int, rng: np.random.Generator) -> np.ndarray:
    """float64 [F] stamps (s) at 10 Hz with sub-millisecond jitter, starting at 0."""
    jitter = np.r_[0.0, rng.normal(0.0, 3e-4, frames - 1)]
    return np.arange(frames) / HZ + jitter


def make_scene(preset: str, rng: np.random.Generator, times: np.ndarray, residential: float = 0.0,
               yard: float = 0.0) -> Scene:
    if preset == "indoor":
        return room_scene(rng, times)
    if yard > 0.0 and rng.random() < yard:
        return yard_scene(rng, times)
    return street_scene(rng, times, residential)


def _progress(total: int, desc: str, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="step", disable=not enabled, leave=False)


def _write(folder: Path, opts: SynthOptions, seed: int, index: int, progress: bool) -> dict[str, list[float]]:
    spec = get_spec(opts.preset)
    indoor = opts.preset == "indoor"
    root = np.random.SeedSequence([seed, index])
    scene_rng, time_rng = (np.random.default_rng(s) for s in root.spawn(2))
    times = frame_times(opts.frames, time_rng)
    scene = make_scene(opts.preset, scene_rng, times, opts.residential, opts.yard)
    cfg = opts.sensor
    z0 = spec.lower[2] + scene.mount - 1.0
    world = WorldObserved(spec.voxel_size, z0, int(np.ceil((spec.extent[2] + 2.0) / spec.voxel_size)))
    gt_frames = list(range(0, opts.frames, opts.gt_every))
    poses = np.stack([scene.sensor_pose(t) for t in times])
    kept: dict[int, Scan] = {}
    stats: dict[str, list[float]] = {"points": [], "covered": [], "scan_s": [], "truth_s": []}
    frame_rngs = [np.random.default_rng(s) for s in np.random.SeedSequence([seed, index, 1]).spawn(opts.frames)]
    with _progress(opts.frames + len(gt_frames), f"sequence {index:02d}", progress) as bar:
        for f, t in enumerate(times):
            start = time.perf_counter()
            scan = cast(scene, float(t), cfg, frame_rngs[f])
            sk.write_scan(folder / "velodyne" / f"{f:06d}.bin", scan.points)
            sk.write_point_labels(folder / "labels" / f"{f:06d}.label", scan.label, scan.instance)
            world.carve(poses[f, :3, 3], scan.points[:, :3].astype(np.float64) @ poses[f, :3, :3].T + poses[f, :3, 3])
            stats["points"].append(len(scan.points))
            stats["scan_s"].append(time.perf_counter() - start)
            if f in gt_frames:
                kept[f] = scan
            bar.update()
        for f in gt_frames:
            start = time.perf_counter()
            scan = kept.pop(f)
            labels, covered = frame_truth(scene, float(times[f]), spec, scan.points, scan.label, indoor,
                                           opts.thin_truth)
            invalid, occluded = frame_visibility(scan.points, poses[f], spec, world)
            vox = folder / "voxels"
            sk.write_voxel_bits(vox / f"{f:06d}.bin", occupancy(scan.points, spec))
            sk.write_voxel_labels(vox / f"{f:06d}.label", labels)
            sk.write_voxel_bits(vox / f"{f:06d}.invalid", invalid)
            sk.write_voxel_bits(vox / f"{f:06d}.occluded", occluded)
            stats["covered"].append(covered)
            stats["truth_s"].append(time.perf_counter() - start)
            bar.update()
    tr = velo_to_cam()
    rel = np.linalg.inv(poses[0]) @ poses
    write_sequence_meta(folder, tr @ rel @ np.linalg.inv(tr), times, tr)
    return stats


def synthesize_sequence(out: str | Path, seed: int, index: int = 0, opts: SynthOptions | None = None,
                        overwrite: bool = False, progress: bool = True) -> tuple[Path, dict[str, list[float]]]:
    """Write sequence `index` (scene drawn from (seed, index)) to OUT/sequences/NN; returns its folder
    and per-frame figures: `points` per scan and `scan_s` seconds per scan frame; per ground-truth
    frame `covered`, the share of its scan's hit voxels that the analytic surfaces hold before the
    scan is added, and `truth_s` seconds. (Scene generation is not in these times.)"""
    opts = opts or SynthOptions()
    opts.check()
    if seed < 0 or not 0 <= index < 100:
        raise SynthError(f"seed must be >= 0 and the sequence index in 0..99, got seed {seed}, index {index}")
    final = Path(out) / "sequences" / f"{index:02d}"
    if final.exists() and not overwrite:
        raise SynthError(f"{final} exists; choose another --out or pass --overwrite")
    with atomic_dir(final) as tmp:
        tmp.mkdir()
        stats = _write(tmp, opts, seed, index, progress)
    return final, stats


def synthesize(out: str | Path, seed: int, sequences: int, opts: SynthOptions | None = None,
               overwrite: bool = False, progress: bool = True, first: int = 0) -> list[Path]:
    """Write sequences FIRST..FIRST+N-1 under OUT/sequences (each drawn from (seed, index), so a dataset can be
    extended or written by several processes); SynthError on bad arguments before anything is written."""
    opts = opts or SynthOptions()
    opts.check()
    if not 1 <= sequences or not 0 <= first or first + sequences > 100:
        raise SynthError(f"sequence indices must lie in 0..99, got first {first}, sequences {sequences}")
    if seed < 0:
        raise SynthError(f"seed must be >= 0, got {seed}")
    indices = range(first, first + sequences)
    taken = [Path(out) / "sequences" / f"{i:02d}" for i in indices]
    if not overwrite and any(p.exists() for p in taken):
        raise SynthError(f"{next(p for p in taken if p.exists())} exists; choose another --out or pass --overwrite")
    return [synthesize_sequence(out, seed, i, opts, overwrite, progress)[0] for i in indices]
