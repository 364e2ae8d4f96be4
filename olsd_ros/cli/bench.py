"""`olsd bench --config CONFIG --out OUT`: the benchmark of docs/benchmark.md (olsd vs baselines, held-out data).

Runs every evaluation of the config as its own `olsd eval` process (peak memory per job), then generation
MMD / KID and the sparse-vs-dense measurement, and writes OUT/bench.json, OUT/bench.md (printed) and
OUT/<scene>_grid.png. An interrupted benchmark continues with --resume.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("bench", help="benchmark olsd against the baselines on held-out data",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default="olsd_ros/configs/bench.yaml", help="bench config YAML")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--scenes", nargs="+", help="only these scenes of the config (default: all)")
    p.add_argument("--root", default=".", help="folder the config's relative paths start from")
    p.add_argument("--models", nargs="+", default=[], metavar="SCENE=DIR",
                   help="score another model dir for a scene than the config's (e.g. kitti=runs/candidate); "
                        "use its own --out")
    extras = p.add_mutually_exclusive_group()
    extras.add_argument("--no-extras", action="store_true", help="skip generation MMD/KID and sparse-vs-dense")
    extras.add_argument("--extras-only", action="store_true",
                        help="only generation MMD/KID and sparse-vs-dense, no evaluation job")
    p.add_argument("--resume", action="store_true", help="continue the interrupted benchmark in OUT")
    p.add_argument("--overwrite", action="store_true", help="discard an earlier benchmark in OUT")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from olsd_ros.bench.config import load_bench_config, with_models
    from olsd_ros.bench.run import benchmark, write_results

    cfg = with_models(load_bench_config(args.config, args.root), args.models)
    scenes = tuple(args.scenes) if args.scenes else tuple(s.name for s in cfg.scenes)
    for name in scenes:
        cfg.scene(name)
    out = Path(args.out)
    bench = benchmark(cfg, args.config, out, scenes, args.resume, args.overwrite, not args.no_extras,
                      not args.no_progress, not args.extras_only)
    print(write_results(out, bench))
    print(f"written: {out / 'bench.json'}, {out / 'bench.md'}")
    failed = [k for rows in bench["rows"].values() for k, r in rows.items() if r.get("missing_jobs")]
    return 1 if failed else 0
