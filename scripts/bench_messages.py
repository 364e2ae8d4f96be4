"""Build and serialisation time of the node's output messages against the number of occupied voxels.

    .venv/bin/python scripts/bench_messages.py [--counts 1000 10000 50000 150000] [--repeats 3]

For each count, a kitti grid with that many random occupied voxels of random classes is turned into
`~/completed_map` (PointCloud2) and `~/semantic_markers` (MarkerArray), then CDR-serialised as rclpy
publishes them. Prints median ms per message and the serialised size.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np
from rclpy.serialization import serialize_message
from std_msgs.msg import Header

from olsd_ros.data.grid_cloud import grid_cloud
from olsd_ros.node.messages import semantic_markers, to_ros_cloud
from olsd_ros.spec import KITTI


def random_grid(count: int, rng: np.random.Generator) -> np.ndarray:
    grid = np.zeros(KITTI.grid, dtype=np.uint8)
    flat = rng.choice(grid.size, size=count, replace=False)
    grid.reshape(-1)[flat] = rng.integers(1, KITTI.num_classes, size=count)
    return grid


def median_ms(fn: Callable[[], object], repeats: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", type=int, nargs="+", default=[1000, 10000, 50000, 150000])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    header = Header(frame_id="velodyne")
    print(f"{'voxels':>8} {'cloud build':>12} {'cloud ser.':>11} {'cloud MB':>9} {'markers build':>14} "
          f"{'markers ser.':>13} {'markers MB':>11}")
    for count in args.counts:
        grid = random_grid(count, rng)
        cb, cloud = median_ms(lambda g=grid: to_ros_cloud(grid_cloud(g, KITTI), header), args.repeats)
        cs, cbytes = median_ms(lambda c=cloud: serialize_message(c), args.repeats)
        mb, markers = median_ms(lambda g=grid: semantic_markers(g, KITTI, header), args.repeats)
        ms, mbytes = median_ms(lambda m=markers: serialize_message(m), args.repeats)
        print(f"{count:8d} {cb:10.1f}ms {cs:9.1f}ms {len(cbytes) / 1e6:9.2f} {mb:12.1f}ms {ms:11.1f}ms "
              f"{len(mbytes) / 1e6:11.2f}")


if __name__ == "__main__":
    main()
