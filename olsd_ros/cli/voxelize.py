"""`olsd voxelize SCAN.bin --preset kitti --out OUT.bin`: a scan -> SemanticKITTI bit-packed occupancy."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("voxelize", help="voxelize a scan into a SemanticKITTI occupancy file")
    p.add_argument("scan", help="SemanticKITTI scan (.bin, float32 x,y,z,intensity)")
    p.add_argument("--preset", default="kitti", help="scene preset (kitti, indoor)")
    p.add_argument("--voxel-version", choices=("1.0", "1.1"), default="1.1",
                   help="1.0 reproduces SemanticKITTI voxel data v1.0 (content one voxel up in z)")
    p.add_argument("--labels", help="point labels (.label); also writes OUT with suffix .label")
    p.add_argument("--out", required=True, help="output .bin (bit-packed occupancy)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from olsd_ros.data import semantickitti as sk
    from olsd_ros.grid import voxelize as vz
    from olsd_ros.spec import get_spec

    spec = get_spec(args.preset)
    scan = sk.read_scan(args.scan)
    occ = vz.occupancy(scan, spec, args.voxel_version)
    sk.write_voxel_bits(args.out, occ)
    print(f"{args.out}: {int(occ.sum())} occupied voxels of {occ.size} from {len(scan)} points")
    if args.labels:
        raw = sk.read_point_labels(args.labels, len(scan))
        grid = vz.semantic_grid(scan, spec.taxonomy.to_learning(raw, args.labels), spec, args.voxel_version)
        out = Path(args.out).with_suffix(".label")
        sk.write_voxel_labels(out, spec.taxonomy.to_raw(grid))
        print(f"{out}: semantic voxel labels (raw ids)")
    return 0
