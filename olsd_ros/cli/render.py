"""`olsd render`: PNG bird's-eye views of a scan and of semantic voxel grids, side by side."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "render", help="bird's-eye PNG of a scan and/or voxel grids (input / prediction / truth)",
        description="Each given item becomes one panel, in the order scan, input, prediction, truth. "
                    "Grids are SemanticKITTI voxel files: .label (uint16 raw ids) or .bin (bit-packed occupancy).")
    p.add_argument("--preset", default="kitti", help="scene preset (kitti, indoor)")
    p.add_argument("--scan", help="scan .bin (float32 x,y,z,intensity)")
    p.add_argument("--scan-labels", help="point labels .label for --scan (colours by class)")
    p.add_argument("--input", help="input voxel grid")
    p.add_argument("--pred", help="predicted voxel grid")
    p.add_argument("--truth", help="ground-truth voxel grid")
    p.add_argument("--invalid", help=".invalid mask drawn light grey under the truth")
    p.add_argument("--out", required=True, help="output PNG")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from olsd_ros.data import semantickitti as sk
    from olsd_ros.data.ssc_dataset import read_scene
    from olsd_ros.errors import DataFormatError
    from olsd_ros.spec import get_spec
    from olsd_ros.viz.bev import grid_bev, save_panels, scan_bev

    spec = get_spec(args.preset)
    tax = spec.taxonomy
    panels, present = [], []
    if args.scan:
        scan = sk.read_scan(args.scan)
        labels = None
        if args.scan_labels:
            labels = tax.to_learning(sk.read_point_labels(args.scan_labels, len(scan)), args.scan_labels)
            present.append(np.unique(labels))
        panels.append(("scan", scan_bev(scan, spec, tax, labels)))
    invalid = sk.read_voxel_bits(args.invalid, spec.grid) if args.invalid else None
    for title, path in (("input", args.input), ("prediction", args.pred), ("truth", args.truth)):
        if not path:
            continue
        if path.endswith(".label"):
            grid = read_scene(path, spec)
        else:
            grid = sk.read_voxel_bits(path, spec.grid).astype(np.uint8) * 255
        present.append(np.unique(grid))
        panels.append((title, grid_bev(grid, tax, invalid if title == "truth" else None)))
    if not panels:
        raise DataFormatError("nothing to render: give --scan and/or --input/--pred/--truth")
    legend = np.unique(np.concatenate(present)) if present else None
    save_panels(args.out, panels, tax, spec, legend)
    print(f"{args.out}: {len(panels)} panel(s)")
    return 0
