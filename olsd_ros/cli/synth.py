"""`olsd synth --preset {kitti,indoor} --seed S --sequences N [--first I] --frames F [--sensor NAME] --out DIR`:
synthetic SemanticKITTI data."""

from __future__ import annotations

import argparse

from olsd_ros.synth.truth import THIN_RULES

# olsd_ros.synth.lidar.SENSORS, without importing it
SENSOR_NAMES = ("hdl64e", "hdl64e_kitti", "ring32", "ring32_measured", "indoor32")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("synth", help="synthesize SemanticKITTI-format sequences (streets or rooms)")
    p.add_argument("--preset", default="kitti", help="scene preset: kitti (streets, HDL-64E-like) or indoor (rooms)")
    p.add_argument("--seed", type=int, default=0, help="seed; the same seed gives bit-identical files")
    p.add_argument("--sequences", type=int, default=1, help="number of sequences, written as 00, 01, ...")
    p.add_argument("--first", type=int, default=0,
                   help="index of the first sequence (extends a dataset: --first 6 --sequences 4 writes 06..09)")
    p.add_argument("--frames", type=int, default=50, help="frames per sequence (10 Hz)")
    p.add_argument("--gt-every", type=int, default=5, help="write ground-truth voxels every n-th frame")
    p.add_argument("--sensor", choices=SENSOR_NAMES,
                   help="the LiDAR (default: the preset's: hdl64e for kitti, indoor32 for indoor); hdl64e_kitti is "
                   "KITTI's HDL-64E as measured from the real sample (its beam table; missing returns from the car's "
                   "body and roof rack, dark and glancing surfaces, range); ring32 is a 32-ring sensor like the real "
                   "driver message in ../shared/data/pointcloud2_real, ring32_measured that sensor as measured "
                   "from the message (its beam table, 1000 columns, its dropout)")
    p.add_argument("--residential", type=float, default=0.0, metavar="SHARE",
                   help="kitti: the share of streets drawn as residential ones (narrow two-way road, cars parked on "
                   "both sides, hedges and front gardens, street trees, rows of houses, like KITTI's); default 0")
    p.add_argument("--yard", type=float, default=0.0, metavar="SHARE",
                   help="kitti: the share of scenes drawn as yards (a courtyard 6-18 m across closed by buildings, "
                   "walls and fences, crossed slowly by a small robot with its sensor 0.5-1.3 m up: close range "
                   "under open sky, like the real 32-ring message); default 0")
    p.add_argument("--thin-truth", choices=THIN_RULES, default=THIN_RULES[0],
                   help="how the ground truth paints solids less than two voxels thick (poles, fences, signs): "
                   "widened to 0.72 voxel, every voxel one of whose corners they reach (the default; 5.3 voxels per "
                   "layer for a pole), or overlap, the voxels they pass through (2-4, like the real sample's poles)")
    p.add_argument("--out", required=True, help="output root; sequences go to OUT/sequences/NN")
    p.add_argument("--overwrite", action="store_true", help="replace sequences that already exist")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.synth.lidar import SENSORS
    from olsd_ros.synth.writer import SynthOptions, synthesize

    lidar = SENSORS[args.sensor]() if args.sensor else None
    opts = SynthOptions(preset=args.preset, frames=args.frames, gt_every=args.gt_every, lidar=lidar,
                        residential=args.residential, yard=args.yard, thin_truth=args.thin_truth)
    folders = synthesize(args.out, args.seed, args.sequences, opts, args.overwrite, not args.no_progress,
                         args.first)
    for folder in folders:
        print(folder)
    return 0
