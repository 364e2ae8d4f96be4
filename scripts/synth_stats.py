"""Synthesize one sequence and print how it compares with SemanticKITTI.

    .venv/bin/python scripts/synth_stats.py --preset kitti --seed 0 --frames 20 --out /tmp/synth

Prints per ground-truth frame the share of the scan's hit voxels occupied in that frame's ground
truth (read back from the written files) and in the analytic surfaces alone; points per scan;
seconds per frame; and the class histogram of occupied ground-truth voxels (all, and valid only)
next to SemanticKITTI's point `content`, both mapped to learning classes.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from olsd_ros.data.sequence import SequenceReader
from olsd_ros.grid.voxelize import occupancy
from olsd_ros.spec import get_spec
from olsd_ros.synth.writer import SynthOptions, synthesize_sequence
from olsd_ros.taxonomy import KITTI_LEARNING_MAP, KITTI_RAW_CONTENT


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="kitti")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    spec = get_spec(args.preset)
    tax = spec.taxonomy
    start = time.perf_counter()
    folder, stats = synthesize_sequence(args.out, args.seed, 0, SynthOptions(args.preset, args.frames),
                                        overwrite=True, progress=False)
    total = time.perf_counter() - start
    reader = SequenceReader(folder, spec.grid)
    hist_all = np.zeros(tax.num_classes)
    hist_valid = np.zeros(tax.num_classes)
    print("frame  hit-voxels-in-GT  in-surfaces-only  GT-occupied  invalid  occluded")
    for f, covered in zip(reader.voxel_frame_ids(), stats["covered"], strict=True):
        frame = reader.frame(f)
        gt = tax.to_learning(frame.voxels["label"], f"voxels/{f:06d}.label")
        hit = occupancy(frame.scan, spec)
        share = float((gt[hit] > 0).mean())
        occ = gt > 0
        hist_all += np.bincount(gt[occ], minlength=tax.num_classes)
        hist_valid += np.bincount(gt[occ & ~frame.voxels["invalid"]], minlength=tax.num_classes)
        print(f"{f:5d}  {share:16.4f}  {covered:16.4f}  {int(occ.sum()):11d}  {frame.voxels['invalid'].mean():7.3f}"
              f"  {frame.voxels['occluded'].mean():8.3f}")
    pts = np.asarray(stats["points"])
    print(f"points per scan: mean {pts.mean():.0f}, min {pts.min()}, max {pts.max()}")
    print(f"seconds per frame: scan frames {np.mean(stats['scan_s']):.2f}, ground-truth work "
          f"{np.mean(stats['truth_s']):.2f} per GT frame; all in {total:.1f} s = {total / args.frames:.2f} s/frame"
          " (scene generation and file writes included)")
    ref = np.zeros(tax.num_classes)
    if args.preset == "kitti":
        for raw, share in KITTI_RAW_CONTENT.items():
            ref[KITTI_LEARNING_MAP[raw]] += share
        ref[0] = 0.0
    print(f"{'class':14s} {'GT all':>8s} {'GT valid':>9s}" + (f" {'KITTI content':>14s}" if ref.any() else ""))
    for c in range(1, tax.num_classes):
        print(f"{tax.class_names[c]:14s} {hist_all[c] / hist_all.sum():8.4f} {hist_valid[c] / hist_valid.sum():9.4f}"
              + (f" {ref[c] / ref.sum():14.4f}" if ref.any() else ""))


if __name__ == "__main__":
    main()
