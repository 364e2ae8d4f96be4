"""A SemanticKITTI sequence folder, read frame by frame.

Layout: `SEQ/velodyne/NNNNNN.bin`, `SEQ/labels/NNNNNN.label` (optional),
`SEQ/voxels/NNNNNN.{bin,label,invalid,occluded}` (optional, usually every 5th frame),
`SEQ/poses.txt`, `SEQ/calib.txt`, `SEQ/times.txt`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from olsd_ros.data import semantickitti as sk
from olsd_ros.errors import DataFormatError

VOXEL_SUFFIXES = ("bin", "label", "invalid", "occluded")


@dataclass
class Frame:
    """One frame. scan float32 [N, 4]; labels uint32 [N] raw (or None);
    pose float64 [4, 4] velodyne -> first velodyne frame; voxels: suffix -> grid (bool, or uint16 for label)."""

    index: int
    time: float
    scan: np.ndarray
    labels: np.ndarray | None
    pose: np.ndarray
    voxels: dict[str, np.ndarray] = field(default_factory=dict)


class SequenceReader:
    """Reads a sequence folder; `len()` frames; iteration yields `Frame`s in order."""

    def __init__(self, root: str | Path, voxel_shape: tuple[int, int, int] = (256, 256, 32)) -> None:
        self.root = Path(root)
        self.voxel_shape = voxel_shape
        velodyne = self.root / "velodyne"
        if not velodyne.is_dir():
            raise DataFormatError(f"{self.root}: not a SemanticKITTI sequence (no velodyne/ folder)")
        self.frame_ids = sorted(int(p.stem) for p in velodyne.glob("*.bin"))
        if not self.frame_ids:
            raise DataFormatError(f"{velodyne}: no .bin scans")
        calib_path = self.root / "calib.txt"
        self.tr_velo_to_cam = sk.velo_to_cam(sk.read_calib(calib_path), calib_path)
        poses = sk.read_poses(self.root / "poses.txt")
        self.times = sk.read_times(self.root / "times.txt")
        last = self.frame_ids[-1]
        if len(poses) <= last or len(self.times) <= last:
            raise DataFormatError(
                f"{self.root}: {len(poses)} poses and {len(self.times)} times for frames up to {last}"
            )
        self.poses = sk.velodyne_poses(poses, self.tr_velo_to_cam)

    def __len__(self) -> int:
        return len(self.frame_ids)

    def __iter__(self) -> Iterator[Frame]:
        for frame_id in self.frame_ids:
            yield self.frame(frame_id)

    def voxel_frame_ids(self) -> list[int]:
        """Frames with a ground-truth or input voxel file."""
        return sorted(int(p.stem) for p in (self.root / "voxels").glob("*.bin"))

    def voxels(self, frame_id: int) -> dict[str, np.ndarray]:
        """The voxel files present for `frame_id`, keyed by suffix."""
        out: dict[str, np.ndarray] = {}
        for suffix in VOXEL_SUFFIXES:
            path = self.root / "voxels" / f"{frame_id:06d}.{suffix}"
            if path.is_file():
                read = sk.read_voxel_labels if suffix == "label" else sk.read_voxel_bits
                out[suffix] = read(path, self.voxel_shape)
        return out

    def frame(self, frame_id: int) -> Frame:
        scan = sk.read_scan(self.root / "velodyne" / f"{frame_id:06d}.bin")
        label_path = self.root / "labels" / f"{frame_id:06d}.label"
        labels = sk.read_point_labels(label_path, len(scan)) if label_path.is_file() else None
        return Frame(frame_id, float(self.times[frame_id]), scan, labels, self.poses[frame_id], self.voxels(frame_id))


def write_sequence_meta(root: str | Path, poses_cam: np.ndarray, times: np.ndarray,
                        tr_velo_to_cam: np.ndarray) -> None:
    """Write poses.txt, times.txt and calib.txt (P0..P3 = a KITTI-like camera, Tr given)."""
    root = Path(root)
    p = np.eye(4)
    p[:3, :3] = [[718.856, 0.0, 607.1928], [0.0, 718.856, 185.2157], [0.0, 0.0, 1.0]]
    sk.write_calib(root / "calib.txt", {"P0": p, "P1": p, "P2": p, "P3": p, "Tr": tr_velo_to_cam})
    sk.write_poses(root / "poses.txt", poses_cam)
    sk.write_times(root / "times.txt", times)
