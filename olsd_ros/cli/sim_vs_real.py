"""`olsd sim-vs-real --real SEQ... --synthetic SEQ... [--synthetic SEQ... --label A --label B] --out DIR`:
synthetic scans against real ones; `--real SEQ --beam-table` prints the real HDL-64E table the simulator uses.
`--cloud MSG` instead of `--real`: one real 32-ring driver message (olsd_ros.bench.ring_sensor) against
synthetic scans of `ring32_measured`; `--cloud MSG --ring-table` prints that sensor's measured table."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("sim-vs-real", help="compare synthetic and real scans (points, rings, missing rays, "
                              "ranges, ground, classes, intensity) with plots")
    p.add_argument("--real", nargs="+", type=Path, help="real SemanticKITTI sequence folders")
    p.add_argument("--cloud", type=Path, help="instead of --real: one CDR-serialized sensor_msgs/PointCloud2 of a "
                   "32-ring driver with a ring field (../shared/data/pointcloud2_real/dds_message.bin)")
    p.add_argument("--synthetic", nargs="+", type=Path, action="append",
                   help="synthetic sequence folders; repeat the option for several groups (one --label each)")
    p.add_argument("--label", action="append",
                   help="a name per --synthetic group, in order (default: synthetic, or synthetic 1, 2, ...)")
    p.add_argument("--out", type=Path, help="output folder (json, png)")
    p.add_argument("--scans", type=int, default=10, help="scans per sequence")
    p.add_argument("--beam-table", action="store_true",
                   help="print the HDL-64E beam table, ego body and rack shadow measured from the --real scans (as "
                   "olsd_ros.synth.lidar's constants) and stop")
    p.add_argument("--ring-table", action="store_true",
                   help="with --cloud: print the 32-ring beam table measured from the message and stop")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.bench.sim_real import beam_table_source, compare, markdown, measure_hdl64e
    from olsd_ros.errors import DataFormatError

    if (args.real is None) == (args.cloud is None):
        raise DataFormatError("give either --real SEQ... (SemanticKITTI sequences) or --cloud MSG (a 32-ring message)")
    if args.cloud is not None:
        return _ring_sensor(args)
    if args.beam_table:
        print(beam_table_source(measure_hdl64e(args.real, args.scans)))
        return 0
    if not args.synthetic or args.out is None:
        raise DataFormatError("give --synthetic SEQ... and --out DIR (or --beam-table)")
    groups = args.synthetic if len(args.synthetic) > 1 or args.label else args.synthetic[0]
    print(markdown(compare(args.real, groups, args.out, args.scans, labels=args.label)))
    print(f"\nfigures: {args.out / 'sim_vs_real.png'}, {args.out / 'missing.png'}, {args.out / 'bev.png'}")
    return 0


def _ring_sensor(args: argparse.Namespace) -> int:
    from olsd_ros.bench import ring_sensor as rs
    from olsd_ros.bench.sim_real import label_groups
    from olsd_ros.errors import DataFormatError
    from olsd_ros.synth.lidar import ring32_measured

    lidar = ring32_measured()
    if args.ring_table:
        xyz, ring = rs.read_cloud(args.cloud)
        print(rs.ring_table_source(rs.measure("real", [(xyz, ring)], len(lidar.elevations), lidar.columns)))
        return 0
    if not args.synthetic or args.out is None:
        raise DataFormatError("give --synthetic SEQ... and --out DIR (or --ring-table)")
    result = rs.compare(args.cloud, label_groups(args.synthetic, args.label), lidar, args.out, args.scans)
    print(rs.markdown(result))
    print(f"\nfigure: {args.out / 'ring_sensor.png'}")
    return 0
