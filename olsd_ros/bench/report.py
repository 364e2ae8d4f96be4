"""The benchmark's results: eval reports merged per table row, written as OUT/bench.json and OUT/bench.md.

A row pools the frames of its jobs (one per held-out sequence): the official metric over the summed confusion
matrices, latency percentiles over all frames, per-stage medians, the largest peak memory of its jobs.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from olsd_ros.bench.jobs import Job, job_dir
from olsd_ros.eval.report import Report
from olsd_ros.spec import get_spec


def merged_row(out: Path, jobs: list[Job]) -> dict[str, Any]:
    """Summary of one table row from its jobs' report.json and job.json (missing or failed jobs are listed)."""
    names = get_spec(jobs[0].preset).taxonomy.class_names
    merged, missing, rss, rcs = None, [], [], []
    for job in jobs:
        d = job_dir(out, job)
        if not (d / "report.json").is_file() or not (d / "job.json").is_file():
            missing.append(job.key)
            continue
        report = Report.read(d / "report.json", names)
        meta = json.loads((d / "job.json").read_text())
        rss.append(meta["max_rss_mib"])
        rcs.append(meta["rc"])
        if merged is None:
            merged = report
        else:
            merged.absorb(report)
    row = {"jobs": len(jobs), "missing_jobs": missing, "exit_codes": rcs,
           "peak_rss_mib": max(rss) if rss else None}
    if merged is not None:
        summary = merged.summary()
        summary.pop("setting")
        row.update(summary)
    return row


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{100 * v:.1f}"


def _ms(v: float | None) -> str:
    return "-" if v is None else f"{v:.0f}"


def markdown(bench: dict[str, Any]) -> str:
    """The Markdown tables of bench.json: per scene the main table, per-class IoU, stages; then the extras."""
    lines = [f"# olsd bench ({bench['created']})", "", f"Machine: {bench['machine']}. Config: `{bench['config']}`.",
             ""]
    for scene, rows in bench["rows"].items():
        lines += _scene_tables(scene, rows)
    if bench.get("model_sizes"):
        lines += ["", "## Model sizes", "", "| scene | stage | parameters | MB |", "|---|---|---|---|"]
        for scene, stages in bench["model_sizes"].items():
            lines += [f"| {scene} | {st} | {v['params']:,} | {v['mb']} |" for st, v in stages.items()]
    for scene, gen in bench.get("generation", {}).items():
        lines += _generation_table(scene, gen)
    for scene, d in bench.get("sparse_vs_dense", {}).items():
        lines += ["", f"## Sparse vs dense latent diffusion, one denoising step: {scene}", "",
                  f"{d['scenes']} held-out structures, {d['device']}, {d['threads']} thread(s), memory: "
                  f"{d['memory_method']}; {d['note']}.", "", dense_table(d)]
    if bench.get("notes"):
        lines += ["", "## Notes", ""] + [f"- {n}" for n in bench["notes"]]
    return "\n".join(lines) + "\n"


def _scene_tables(scene: str, rows: dict[str, dict[str, Any]]) -> list[str]:
    lines = ["", f"## {scene}", "",
             "Geometry-only rows first; \"oracle\" rows are fed the dataset's point labels or its coarse structure. "
             "Observed / unobserved: the scored voxels the frame's scan hit or carved, and the rest.", "",
             "| row | frames (failed) | IoU % | mIoU % | observed IoU % | unobserved IoU / mIoU % | precision % "
             "| recall % | latency ms median / p90 | peak RSS MiB |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in rows.items():
        if "frames" not in r:
            lines.append(f"| {name} | not run ({len(r['missing_jobs'])} jobs missing) | | | | | | | | |")
            continue
        lat, seen, unseen = r["latency_ms"], r.get("observed") or {}, r.get("unobserved") or {}
        lines.append(f"| {name} | {r['frames']} ({r['failed']}) | {_pct(r['iou'])} | {_pct(r['miou'])} | "
                     f"{_pct(seen.get('iou'))} | {_pct(unseen.get('iou'))} / {_pct(unseen.get('miou'))} | "
                     f"{_pct(r['precision'])} | {_pct(r['recall'])} | {_ms(lat['median'])} / {_ms(lat['p90'])} | "
                     f"{r['peak_rss_mib'] if r['peak_rss_mib'] is not None else '-'} |")
    semantic = {n: r for n, r in rows.items() if r.get("per_class_iou")}
    if semantic:
        classes = list(next(iter(semantic.values()))["per_class_iou"])
        lines += ["", f"Per-class IoU % ({scene})", "", "| class | " + " | ".join(semantic) + " |",
                  "|---|" + "---|" * len(semantic)]
        for c in classes:
            lines.append(f"| {c} | " + " | ".join(_pct(r["per_class_iou"][c]) for r in semantic.values()) + " |")
    staged = {n: r for n, r in rows.items() if r.get("stages_ms")}
    if staged:
        stages = list(dict.fromkeys(s for r in staged.values() for s in r["stages_ms"]))
        lines += ["", f"Per-stage median ms ({scene})", "", "| row | " + " | ".join(stages) + " |",
                  "|---|" + "---|" * len(stages)]
        for n, r in staged.items():
            lines.append(f"| {n} | " + " | ".join(_ms(r["stages_ms"].get(s)) for s in stages) + " |")
    return lines


def _generation_table(scene: str, gen: dict[str, Any]) -> list[str]:
    lines = ["", f"## Generation: {scene}", "", f"Feature: {gen.get('feature', '-')}.", "",
             "Ground coverage: share of columns occupied in the lowest metre; upright: share of columns occupied 2 m "
             "or more above the ground (walls, crowns, poles); held-out scenes in brackets. Class TV: "
             "total-variation distance of the class shares to the held-out scenes'.", "",
             "| set | DDIM steps | MMD^2 (RBF) | KID (mean +- std) | ground coverage % | upright % | class TV | "
             "scenes | ms / scene |", "|---|---|---|---|---|---|---|---|---|"]
    for name, g in gen.items():
        if isinstance(g, dict) and "mmd" in g:
            ground, upright = (f"{_pct(g[k])} ({_pct(g[k + '_reference'])})" if k in g else "-"
                               for k in ("ground_coverage", "upright_coverage"))
            tv = f"{g['class_share_tv']:.3f}" if "class_share_tv" in g else "-"
            steps = (f"{g['structure_steps'] if g['structure_steps'] is not None else 'given'} + {g['latent_steps']}"
                     if "structure_steps" in g else "-")
            spread = "n/a" if g["kid_std"] is None else f"{g['kid_std']:.4f}"  # None: every subset was the whole set
            lines.append(f"| {name} | {steps} | {g['mmd']:.4f} | {g['kid_mean']:.4f} +- {spread} | "
                         f"{ground} | {upright} | {tv} | {g.get('samples', '-')} | {_ms(g.get('ms_per_scene'))} |")
    lines += [""] + [f"- {name}: {g}" for name, g in gen.items() if isinstance(g, str) and name != "feature"]
    return lines


def dense_table(r: dict[str, Any]) -> str:
    """Markdown table of a `sparse_vs_dense` result."""
    s, d, d2 = r["sparse"], r["dense"], r["dense_2x"]
    rows = ["| net | latent grid | rows / cells (level 0, 1) | params | step ms | peak MiB | features MiB | "
            "latents MiB |", "| --- | --- | --- | --- | --- | --- | --- | --- |",
            f"| sparse graph (shipped) | depth-5 graph | {s['rows']['5']['mean']:.0f}, {s['rows']['4']['mean']:.0f} | "
            f"{s['params']} | {s['step_ms']:.0f} | {s['peak_mib']:.1f} | {s['feature_mib']:.2f} | "
            f"{s['latent_mib']:.2f} |"]
    for name, x in (("dense", d), ("dense 2x", d2)):
        grid = "x".join(str(v) for v in x["grid"])
        rows.append(f"| {name} (untrained) | {grid} | {x['cells'][0]}, {x['cells'][1]} | {d['params']} | "
                    f"{x['step_ms']:.0f} | {x['peak_mib']:.1f} | {x['feature_mib']:.2f} | {x['latent_mib']:.2f} |")
    if "sparse_rows_d6" in d2:
        rows.append(f"\nsparse depth-6 graph rows (no net runs there): {d2['sparse_rows_d6']['mean']:.0f} mean "
                    f"({d2['sparse_latent_mib_d6']:.2f} MiB of latents) vs {d2['cells'][0]} dense cells")
    return "\n".join(rows)
