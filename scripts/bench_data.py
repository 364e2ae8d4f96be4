"""Benchmark of the data path on this machine: voxelize and ray-carve a real ~120k-point scan,
synthesize frames, write and read ROS 2 bags. Prints a JSON report (no figure is asserted anywhere).

    .venv/bin/python scripts/bench_data.py [--shared ../shared] [--repeats 5]
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.bags import read_clouds, write_kitti_bag
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.spec import KITTI
from olsd_ros.synth.writer import SynthOptions, synthesize


def median_ms(fn: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return round(statistics.median(times), 1)


def bench_bag(seq: Path, tmp: Path, storage: str, repeats: int) -> dict[str, float]:
    def write() -> None:
        write_kitti_bag(seq, tmp / f"bag_{storage}", storage=storage, with_labels=True, overwrite=True, progress=False)

    write_ms = median_ms(write, repeats)
    read_ms = median_ms(lambda: sum(1 for _ in read_clouds(tmp / f"bag_{storage}")), repeats)
    frames = len(list((seq / "velodyne").glob("*.bin")))
    return {"frames": frames, "write_ms": write_ms, "read_ms": read_ms,
            "write_ms_per_frame": round(write_ms / frames, 2), "read_ms_per_frame": round(read_ms / frames, 2)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shared", default=str(Path(__file__).resolve().parents[2] / "shared"))
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--synth-frames", type=int, default=10)
    args = parser.parse_args()
    real = Path(args.shared) / "data" / "semantickitti_mini" / "sequences" / "00"
    scan = sk.read_scan(real / "velodyne" / "000000.bin")
    report: dict[str, object] = {"points": len(scan)}
    report["voxelize_ms"] = median_ms(lambda: vz.occupancy(scan, KITTI, "1.0"), args.repeats)
    learn = KITTI.taxonomy.to_learning(sk.read_point_labels(real / "labels" / "000000.label"))
    report["semantic_voxelize_ms"] = median_ms(lambda: vz.semantic_grid(scan, learn, KITTI), args.repeats)
    report["ray_carve_ms"] = median_ms(lambda: carving.tri_state(scan, KITTI), max(1, args.repeats // 2))
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        t0 = time.perf_counter()
        (seq,) = synthesize(tmp / "synth", 0, 1, SynthOptions("kitti", args.synth_frames, 5), progress=False)
        total = time.perf_counter() - t0
        gt = len(list((seq / "voxels").glob("*.label")))
        points = [len(sk.read_scan(p)) for p in sorted((seq / "velodyne").glob("*.bin"))]
        report["synth"] = {"frames": args.synth_frames, "ground_truth_frames": gt, "seconds": round(total, 2),
                           "seconds_per_frame": round(total / args.synth_frames, 2),
                           "points_per_scan_median": int(np.median(points))}
        report["bag_real_sample"] = {s: bench_bag(real, tmp, s, max(1, args.repeats // 2)) for s in ("mcap", "sqlite3")}
        report["bag_synthetic"] = {s: bench_bag(seq, tmp, s, max(1, args.repeats // 2)) for s in ("mcap", "sqlite3")}
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
