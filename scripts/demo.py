"""`make demo`: the data path end to end on generated data, printing where every output is.

synthesize a short KITTI-like sequence -> write it as a ROS 2 bag (mcap) -> read the bag back ->
voxelize and ray-carve each scan -> bird's-eye pictures (scan, observed voxels, ground truth).
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import numpy as np
from tqdm import tqdm

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.bags import bag_info, read_clouds, write_kitti_bag
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.spec import KITTI
from olsd_ros.synth.writer import SynthOptions, synthesize
from olsd_ros.viz.bev import grid_bev, save_panels, scan_bev


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="demo_out", help="output folder (replaced)")
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--frames", type=int, default=10)
    args = parser.parse_args()
    out = Path(args.out)
    if out.exists():
        shutil.rmtree(out)
    print(f"1/4 synthesizing {args.frames} frames (seed {args.seed}) ...")
    (seq,) = synthesize(out / "synth", args.seed, 1, SynthOptions("kitti", args.frames, 5))
    print("2/4 writing the ROS 2 bag ...")
    bag = write_kitti_bag(seq, out / "bag", storage="mcap", with_labels=True)
    info = bag_info(bag)
    print(f"    {bag}: {info['message_count']} messages, {info['duration_s']:.1f} s, topics {sorted(info['topics'])}")
    print("3/4 reading the bag back, voxelizing and ray-carving every scan ...")
    pictures = out / "pictures"
    tax = KITTI.taxonomy
    rows = []
    for i, cloud in enumerate(tqdm(list(read_clouds(bag)), desc="scans")):
        state = carving.tri_state(cloud.xyz, KITTI)
        occ = state == carving.OCCUPIED
        free = (state == carving.FREE).sum()
        rows.append((i, len(cloud.xyz), int(occ.sum()), int(free)))
        truth_path = seq / "voxels" / f"{i:06d}.label"
        if not truth_path.is_file():
            continue
        labels = tax.to_learning(cloud.labels) if cloud.labels is not None else None
        observed = vz.semantic_grid(cloud.xyz, labels, KITTI) if labels is not None else occ.astype(np.uint8) * 255
        truth = tax.to_learning(sk.read_voxel_labels(truth_path, KITTI.grid))
        invalid = sk.read_voxel_bits(seq / "voxels" / f"{i:06d}.invalid", KITTI.grid)
        panels = [("scan", scan_bev(cloud.xyz, KITTI, tax, labels)), ("observed voxels", grid_bev(observed, tax)),
                  ("ground truth", grid_bev(truth, tax, invalid))]
        save_panels(pictures / f"{i:06d}.png", panels, tax, KITTI, np.unique(truth))
    print("4/4 summary")
    for i, n, occ, free in rows:
        print(f"    scan {i:02d}: {n} points -> {occ} occupied, {free} carved-free voxels")
    print(f"\noutputs:\n  sequence  {seq}\n  bag       {bag}\n  pictures  {pictures}/*.png")


if __name__ == "__main__":
    main()
