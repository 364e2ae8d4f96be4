"""`olsd sim-vs-real`: how synthetic scans differ from real ones, side by side.

Per scan: points, returns per ring (rings recovered from the elevation angle against the sensor's beam table),
the share of rays that returned, the range distribution, the ground share (points labeled road, parking,
sidewalk, other-ground or terrain), the class shares of the labeled points, intensity. Written as
OUT/sim_vs_real.json, a figure OUT/sim_vs_real.png (histograms and per-ring curves) and OUT/bev.png (one scan
of each side), and a Markdown table on stdout.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from olsd_ros.data import semantickitti as sk
from olsd_ros.data.sequence import SequenceReader
from olsd_ros.errors import DataFormatError
from olsd_ros.spec import KITTI
from olsd_ros.synth.lidar import LidarConfig, hdl64e

GROUND = ("road", "parking", "sidewalk", "other-ground", "terrain")
RANGE_BINS = np.arange(0.0, 82.0, 2.0)


@dataclass
class SideStats:
    """The statistics of one side (real or synthetic) over its scans."""

    name: str
    scans: int
    points: np.ndarray          # [S] points per scan
    returned: np.ndarray        # [S] share of the sensor's rays that returned
    per_ring: np.ndarray        # [S, beams] points per ring
    ranges: np.ndarray          # [len(RANGE_BINS) - 1] share of points per range bin
    ground: np.ndarray          # [S] share of points on ground classes
    classes: np.ndarray         # [C] share of the labeled points per learning class
    intensity: np.ndarray       # [10] share of points per intensity decile (0..1)
    median_range: float


def ring_of(xyz: np.ndarray, lidar: LidarConfig) -> np.ndarray:
    """int [N]: the beam whose elevation is nearest each point's (the KITTI .bin format has no ring field)."""
    elev = np.degrees(np.arctan2(xyz[:, 2], np.hypot(xyz[:, 0], xyz[:, 1])))
    table = np.asarray(lidar.elevations)
    order = np.argsort(table)
    at = np.clip(np.searchsorted(table[order], elev), 1, len(table) - 1)
    lower, upper = order[at - 1], order[at]
    return np.where(np.abs(elev - table[lower]) <= np.abs(elev - table[upper]), lower, upper)


def side_stats(name: str, sequences: list[Path], lidar: LidarConfig, limit: int) -> SideStats:
    """Statistics of up to `limit` scans per sequence."""
    tax = KITTI.taxonomy
    ground_ids = [tax.class_names.index(c) for c in GROUND]
    points, returned, rings, ground, intensity = [], [], [], [], np.zeros(10)
    ranges, classes, all_ranges = np.zeros(len(RANGE_BINS) - 1), np.zeros(tax.num_classes), []
    for seq in sequences:
        reader = SequenceReader(seq)
        for fid in reader.frame_ids[:limit]:
            scan = sk.read_scan(seq / "velodyne" / f"{fid:06d}.bin")
            xyz, r = scan[:, :3], np.linalg.norm(scan[:, :3], axis=1)
            points.append(len(scan))
            returned.append(len(scan) / (len(lidar.elevations) * lidar.columns))
            rings.append(np.bincount(ring_of(xyz, lidar), minlength=len(lidar.elevations)))
            ranges += np.histogram(np.clip(r, 0, RANGE_BINS[-1] - 1e-3), RANGE_BINS)[0]
            all_ranges.append(r)
            intensity += np.histogram(np.clip(scan[:, 3], 0, 1), 10, (0, 1))[0]
            label_path = seq / "labels" / f"{fid:06d}.label"
            if label_path.is_file():
                learn = tax.to_learning(sk.read_point_labels(label_path, len(scan)))
                counts = np.bincount(learn, minlength=tax.num_classes)
                classes += counts
                ground.append(counts[ground_ids].sum() / max(counts[1:].sum(), 1))
    if not points:
        raise DataFormatError(f"{name}: no scans in {[str(s) for s in sequences]}")
    classes[0] = 0
    return SideStats(name, len(points), np.array(points), np.array(returned), np.array(rings),
                     ranges / ranges.sum(), np.array(ground), classes / max(classes.sum(), 1),
                     intensity / intensity.sum(), float(np.median(np.concatenate(all_ranges))))


def _summary(s: SideStats) -> dict[str, Any]:
    tax = KITTI.taxonomy
    top = np.argsort(s.classes)[::-1][:6]
    empty_rings = int((s.per_ring.mean(0) < 1).sum())
    return {"scans": s.scans, "points_median": float(np.median(s.points)), "returned_share": float(s.returned.mean()),
            "empty_rings": empty_rings, "points_per_ring_cv": float(s.per_ring.mean(0).std() / s.per_ring.mean()),
            "median_range_m": s.median_range, "share_beyond_20m": float(s.ranges[RANGE_BINS[:-1] >= 20].sum()),
            "ground_share": float(s.ground.mean()) if len(s.ground) else None,
            "intensity_median_decile": int(np.searchsorted(np.cumsum(s.intensity), 0.5)),
            "top_classes": {tax.class_names[i]: float(s.classes[i]) for i in top if s.classes[i] > 0}}


def compare(real: list[Path], synthetic: list[Path], out: Path, limit: int = 10,
            lidar: LidarConfig | None = None) -> dict[str, Any]:
    """Both sides' statistics; writes OUT/sim_vs_real.json, .png and bev.png; returns the summaries."""
    lidar = lidar or hdl64e()
    sides = [side_stats("real", real, lidar, limit), side_stats("synthetic", synthetic, lidar, limit)]
    result = {"sensor": {"beams": len(lidar.elevations), "columns": lidar.columns},
              **{s.name: _summary(s) for s in sides}}
    out.mkdir(parents=True, exist_ok=True)
    (out / "sim_vs_real.json").write_text(json.dumps(result, indent=2))
    _figure(out / "sim_vs_real.png", sides)
    _bevs(out / "bev.png", real[0], synthetic[0])
    return result


def _figure(path: Path, sides: list[SideStats]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from olsd_ros.data.atomic import atomic_path

    tax = KITTI.taxonomy
    fig, ax = plt.subplots(2, 3, figsize=(15, 8))
    for s in sides:
        ax[0, 0].hist(s.points / 1000, bins=10, alpha=0.6, label=s.name)
        ax[0, 1].plot(s.per_ring.mean(0), marker=".", label=s.name)
        ax[0, 2].step(RANGE_BINS[:-1], s.ranges, where="post", label=s.name)
        ax[1, 0].bar(np.arange(10) / 10 + (0.05 if s.name == "real" else 0.0), s.intensity, width=0.05, label=s.name)
        ax[1, 1].hist(s.ground, bins=np.linspace(0, 1, 21), alpha=0.6, label=s.name)
    ids = np.arange(1, tax.num_classes)
    for k, s in enumerate(sides):
        ax[1, 2].bar(ids + 0.4 * k - 0.2, s.classes[1:], width=0.4, label=s.name)
    ax[1, 2].set_xticks(ids, tax.class_names[1:], rotation=90, fontsize=7)
    titles = ("points per scan (thousands)", "points per ring (0 = top beam)", "share of points per range (m)",
              "intensity (share per decile)", "ground share of labeled points", "class share of labeled points")
    for a, title in zip(ax.flat, titles, strict=True):
        a.set_title(title, fontsize=10)
        a.legend(fontsize=8)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    plt.close(fig)


def _bevs(path: Path, real: Path, synthetic: Path) -> None:
    from olsd_ros.viz.bev import save_panels, scan_bev

    tax, panels = KITTI.taxonomy, []
    for name, seq in (("real", real), ("synthetic", synthetic)):
        fid = SequenceReader(seq).frame_ids[0]
        scan = sk.read_scan(seq / "velodyne" / f"{fid:06d}.bin")
        label_path = seq / "labels" / f"{fid:06d}.label"
        labels = tax.to_learning(sk.read_point_labels(label_path, len(scan))) if label_path.is_file() else None
        panels.append((f"{name} scan", scan_bev(scan[:, :3], KITTI, tax, labels)))
    save_panels(path, panels, tax, KITTI)


def markdown(result: dict[str, Any]) -> str:
    """The summaries as a Markdown table (real | synthetic)."""
    rows = [("scans", "scans", "{:d}"), ("points per scan (median)", "points_median", "{:,.0f}"),
            ("rays that returned", "returned_share", "{:.0%}"), ("rings without points", "empty_rings", "{:d}"),
            ("points per ring, coefficient of variation", "points_per_ring_cv", "{:.2f}"),
            ("median range (m)", "median_range_m", "{:.1f}"), ("points beyond 20 m", "share_beyond_20m", "{:.0%}"),
            ("ground share of labeled points", "ground_share", "{:.0%}"),
            ("median intensity decile", "intensity_median_decile", "{:d}")]
    lines = ["| | real | synthetic |", "|---|---|---|"]
    for title, key, fmt in rows:
        cells = ["-" if result[side][key] is None else fmt.format(result[side][key]) for side in ("real", "synthetic")]
        lines.append(f"| {title} | {cells[0]} | {cells[1]} |")
    tops = [", ".join(f"{k} {v:.0%}" for k, v in result[side]["top_classes"].items()) for side in ("real", "synthetic")]
    lines.append(f"| most frequent classes | {tops[0]} | {tops[1]} |")
    return "\n".join(lines)
