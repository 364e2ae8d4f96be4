"""`olsd sim-vs-real`: how synthetic scans differ from real ones, side by side.

Per scan: points, returns per ring, the share of each ring's turn that returned (from the azimuth gaps between a
ring's points), where the missing rays lie (ring by 1 deg of azimuth; beside which classes), the range
distribution, the ground share (points labeled road, parking, sidewalk, other-ground or terrain), the class
shares of the labeled points, intensity. Rings are recovered from the scan order (KITTI `.bin` scans and the
simulator's both store the points ring by ring, each ring one turn in azimuth order), or, where that fails, from
each point's elevation against a beam table. One real side and one or more labeled synthetic groups; written
as OUT/sim_vs_real.json, OUT/sim_vs_real.png (histograms and per-ring curves), OUT/missing.png (where rays
went missing) and OUT/bev.png (one scan of each side), and a Markdown table on stdout.

`measure_hdl64e` derives the real HDL-64E beam table, per-ring return shares, the ego car's footprint and the
per-beam losses that `olsd_ros.synth.lidar.hdl64e_kitti` uses (`olsd sim-vs-real --real SEQ --beam-table`).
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
from olsd_ros.synth.lidar import EgoBody, LidarConfig, ReturnModel, hdl64e_kitti

GROUND = ("road", "parking", "sidewalk", "other-ground", "terrain")
BESIDE = ("car", "vegetation", "building", "road", "pole")  # classes whose neighbouring misses the summary lists
RANGE_BINS = np.arange(0.0, 82.0, 2.0)
AZ_BINS = 360  # 1 deg azimuth bins of the missing-ray maps
SHORT_GAP = 10  # rays: longer gaps (sky, open space) are not counted as misses beside a surface
TWO_PI = 2.0 * np.pi


@dataclass
class SideStats:
    """The statistics of one side (real or a synthetic group) over its scans."""

    name: str
    scans: int
    points: np.ndarray          # [S] points per scan
    returned: np.ndarray        # [S] points per scan over the sensor's rays (beams x columns)
    per_ring: np.ndarray        # [S, beams] points per ring
    coverage: np.ndarray        # [S, beams] share of each ring's turn that returned (1 - missing rays / rays)
    empty_bins: np.ndarray      # [beams, AZ_BINS] share of scans whose ring has no point in that 1 deg bin
    beside: np.ndarray          # [C] share of rays missing in short gaps next to points of each learning class
    ranges: np.ndarray          # [len(RANGE_BINS) - 1] share of points per range bin
    ground: np.ndarray          # [S] share of points on ground classes
    classes: np.ndarray         # [C] share of the labeled points per learning class
    intensity: np.ndarray       # [10] share of points per intensity decile (0..1)
    median_range: float
    by_order: int               # scans whose rings came from the scan order (the rest: from elevations)


def azimuth(xyz: np.ndarray) -> np.ndarray:
    """float64 [N]: azimuth (rad) in [0, 2 pi), counter-clockwise from forward (x); within 1e-5 rad below a full
    turn counts as 0, so a point on the forward axis starts its ring whatever its rounding."""
    az = np.mod(np.arctan2(xyz[:, 1].astype(np.float64), xyz[:, 0].astype(np.float64)), TWO_PI)
    return np.where(az > TWO_PI - 1e-5, 0.0, az)


def rings_by_order(xyz: np.ndarray, beams: int, min_points: int = 8) -> np.ndarray | None:
    """int [N]: each point's ring from the scan order, or None where the order does not give `beams` rings.

    A scan stored ring by ring, each ring one turn counter-clockwise from forward (KITTI, the simulator), has
    azimuths rising within a ring and falling by more than half a turn where the next ring starts. Azimuth
    jitter across the forward cut makes spurious wraps that leave segments of a few points: segments under
    `min_points` are merged into the one before (the first into the one after). The first ring may start
    mid-turn and any ring may have gaps; a ring with no points at all makes the count wrong (-> None)."""
    if len(xyz) == 0:
        return None
    az = azimuth(xyz)
    starts = np.r_[0, np.nonzero(np.diff(az) < -np.pi)[0] + 1]
    while len(starts) > 1:
        lengths = np.diff(np.r_[starts, len(az)])
        tiny = np.nonzero(lengths < min_points)[0]
        if not len(tiny):
            break
        k = int(tiny[0])
        starts = np.delete(starts, k if k > 0 else 1)  # drop its own start (merge back), or the next one's
    if len(starts) != beams:
        return None
    return np.repeat(np.arange(beams), np.diff(np.r_[starts, len(az)]))


def ring_of(xyz: np.ndarray, lidar: LidarConfig) -> np.ndarray:
    """int [N]: the beam whose elevation is nearest each point's (for scans whose order gives no rings)."""
    elev = np.degrees(np.arctan2(xyz[:, 2], np.hypot(xyz[:, 0], xyz[:, 1])))
    table = np.asarray(lidar.elevations)
    order = np.argsort(table)
    at = np.clip(np.searchsorted(table[order], elev), 1, len(table) - 1)
    lower, upper = order[at - 1], order[at]
    return np.where(np.abs(elev - table[lower]) <= np.abs(elev - table[upper]), lower, upper)


def ring_gaps(az: np.ndarray, ring: np.ndarray, beams: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Missing rays from the azimuth gaps within each ring.

    az float [N] (rad, [0, 2 pi)), ring int [N]. A ring's step is the median gap between its points in azimuth
    order; a gap over 1.5 steps holds gap / step - 1 missing rays. Returns coverage float [beams] (the share of
    each ring's turn that returned; 0 for a ring without points), order int [N] (the points sorted by ring and
    azimuth) and missing float [N] (missing rays after each point of `order`, up to the next one of its ring)."""
    order = np.lexsort((az, ring))
    a, r = az[order], ring[order]
    first = np.searchsorted(r, np.arange(beams))
    count = np.bincount(r, minlength=beams)
    nxt = np.r_[a[1:], 0.0]
    last = np.r_[r[1:] != r[:-1], True]
    nxt[last] = a[first[r[last]]] + TWO_PI  # the last point of a ring: the gap back to its first
    gap = nxt - a
    coverage, missing = np.zeros(beams), np.zeros(len(a))
    for b in np.nonzero(count)[0]:
        s = slice(first[b], first[b] + count[b])
        step = max(float(np.median(gap[s])), 1e-6)
        m = np.where(gap[s] > 1.5 * step, gap[s] / step - 1.0, 0.0)
        missing[s] = m
        coverage[b] = max(0.0, 1.0 - m.sum() / (TWO_PI / step))
    return coverage, order, missing


def _rings(xyz: np.ndarray, lidar: LidarConfig) -> tuple[np.ndarray, bool]:
    ring = rings_by_order(xyz, len(lidar.elevations))
    return (ring, True) if ring is not None else (ring_of(xyz, lidar), False)


def side_stats(name: str, sequences: list[Path], lidar: LidarConfig, limit: int) -> SideStats:
    """Statistics of up to `limit` scans per sequence; `lidar` gives the beam count, the rays per scan and the
    elevation table for scans whose order gives no rings."""
    tax = KITTI.taxonomy
    ground_ids = [tax.class_names.index(c) for c in GROUND]
    beams = len(lidar.elevations)
    points, returned, rings, coverage, ground, intensity, by_order = [], [], [], [], [], np.zeros(10), 0
    ranges, classes, all_ranges = np.zeros(len(RANGE_BINS) - 1), np.zeros(tax.num_classes), []
    empty, miss_c, pts_c = np.zeros((beams, AZ_BINS)), np.zeros(tax.num_classes), np.zeros(tax.num_classes)
    for seq in sequences:
        reader = SequenceReader(seq)
        for fid in reader.frame_ids[:limit]:
            scan = sk.read_scan(seq / "velodyne" / f"{fid:06d}.bin")
            xyz, r = scan[:, :3], np.linalg.norm(scan[:, :3], axis=1)
            ring, ordered = _rings(xyz, lidar)
            by_order += ordered
            az = azimuth(xyz)
            cov, order, missing = ring_gaps(az, ring, beams)
            points.append(len(scan))
            returned.append(len(scan) / (beams * lidar.columns))
            rings.append(np.bincount(ring, minlength=beams))
            coverage.append(cov)
            hit = np.zeros((beams, AZ_BINS), bool)
            hit[ring, np.minimum((az * AZ_BINS / TWO_PI).astype(int), AZ_BINS - 1)] = True
            empty += ~hit
            ranges += np.histogram(np.clip(r, 0, RANGE_BINS[-1] - 1e-3), RANGE_BINS)[0]
            all_ranges.append(r)
            intensity += np.histogram(np.clip(scan[:, 3], 0, 1), 10, (0, 1))[0]
            label_path = seq / "labels" / f"{fid:06d}.label"
            if label_path.is_file():
                learn = tax.to_learning(sk.read_point_labels(label_path, len(scan)))
                counts = np.bincount(learn, minlength=tax.num_classes)
                classes += counts
                ground.append(counts[ground_ids].sum() / max(counts[1:].sum(), 1))
                # a short gap's missing rays count half to the point before it and half to the one after
                short = np.where(missing <= SHORT_GAP, missing, 0.0) / 2
                lab = learn[order]
                after = np.r_[lab[1:], lab[:1]]
                last = np.r_[ring[order][1:] != ring[order][:-1], True]
                after[last] = lab[np.searchsorted(ring[order], ring[order][last])]  # the ring's first point
                miss_c += np.bincount(lab, short, tax.num_classes) + np.bincount(after, short, tax.num_classes)
                pts_c += counts
    if not points:
        raise DataFormatError(f"{name}: no scans in {[str(s) for s in sequences]}")
    classes[0] = 0
    return SideStats(name, len(points), np.array(points), np.array(returned), np.array(rings), np.array(coverage),
                     empty / len(points), miss_c / np.maximum(miss_c + pts_c, 1), ranges / ranges.sum(),
                     np.array(ground), classes / max(classes.sum(), 1), intensity / intensity.sum(),
                     float(np.median(np.concatenate(all_ranges))), by_order)


def _summary(s: SideStats) -> dict[str, Any]:
    tax = KITTI.taxonomy
    top = np.argsort(s.classes)[::-1][:6]
    empty_rings = int((s.per_ring.mean(0) < 1).sum())
    cov = s.coverage.mean(0)
    labeled = s.classes.sum() > 0
    return {"scans": s.scans, "rings_from_order": s.by_order, "points_median": float(np.median(s.points)),
            "returned_share": float(s.returned.mean()), "empty_rings": empty_rings,
            "points_per_ring_cv": float(s.per_ring.mean(0).std() / s.per_ring.mean()),
            "turn_returned": float(cov.mean()), "turn_returned_top8": float(cov[:8].mean()),
            "turn_returned_lowest8": float(cov[-8:].mean()), "turn_returned_ring_cv": float(cov.std() / cov.mean()),
            "median_range_m": s.median_range, "share_beyond_20m": float(s.ranges[RANGE_BINS[:-1] >= 20].sum()),
            "ground_share": float(s.ground.mean()) if len(s.ground) else None,
            "intensity_median_decile": int(np.searchsorted(np.cumsum(s.intensity), 0.5)),
            "missing_beside": {c: float(s.beside[tax.class_names.index(c)]) for c in BESIDE} if labeled else None,
            "top_classes": {tax.class_names[i]: float(s.classes[i]) for i in top if s.classes[i] > 0},
            "class_shares": {tax.class_names[i]: float(c) for i, c in enumerate(s.classes) if c > 0}}


def class_distance(a: dict[str, float], b: dict[str, float]) -> float:
    """Total-variation distance (0..1) of two class-share dicts (class name -> share of labeled points)."""
    return 0.5 * sum(abs(a.get(k, 0.0) - b.get(k, 0.0)) for k in set(a) | set(b))


def label_groups(synthetic: list[Path] | list[list[Path]],
                 labels: list[str] | None) -> list[tuple[str, list[Path]]]:
    """(label, sequences) per synthetic group; default labels synthetic / synthetic 1, 2, ...; DataFormatError
    unless the labels are distinct, one per group and not the result's own keys."""
    groups = [list(g) for g in synthetic] if synthetic and isinstance(synthetic[0], list | tuple) else [synthetic]
    if labels is None:
        labels = ["synthetic"] if len(groups) == 1 else [f"synthetic {k + 1}" for k in range(len(groups))]
    if len(labels) != len(groups) or len(set(labels)) != len(labels) or "real" in labels or "sensor" in labels:
        raise DataFormatError(f"need one distinct label (not 'real' or 'sensor') per synthetic group: {labels}")
    return list(zip(labels, groups, strict=True))


def compare(real: list[Path], synthetic: list[Path] | list[list[Path]], out: Path, limit: int = 10,
            lidar: LidarConfig | None = None, labels: list[str] | None = None) -> dict[str, Any]:
    """The real side's and each synthetic group's statistics (`synthetic`: one list of sequence folders, or a
    list of groups with `labels`, default "synthetic" / "synthetic 1", ...); writes OUT/sim_vs_real.json,
    sim_vs_real.png, missing.png and bev.png; returns {"sensor": ..., name: summary, ...}."""
    lidar = lidar or hdl64e_kitti()
    groups = label_groups(synthetic, labels)
    sides = [side_stats("real", real, lidar, limit)] + [side_stats(n, g, lidar, limit) for n, g in groups]
    result = {"sensor": {"beams": len(lidar.elevations), "columns": lidar.columns},
              **{s.name: _summary(s) for s in sides}}
    out.mkdir(parents=True, exist_ok=True)
    (out / "sim_vs_real.json").write_text(json.dumps(result, indent=2))
    _figure(out / "sim_vs_real.png", sides)
    _missing_maps(out / "missing.png", sides)
    _bevs(out / "bev.png", [("real", real[0])] + [(n, g[0]) for n, g in groups])
    return result


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> None:
    from olsd_ros.data.atomic import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    _plt().close(fig)


def _figure(path: Path, sides: list[SideStats]) -> None:
    plt = _plt()
    tax = KITTI.taxonomy
    fig, ax = plt.subplots(2, 4, figsize=(20, 8))
    width = 0.8 / len(sides)
    ids = np.arange(1, tax.num_classes)
    for k, s in enumerate(sides):
        shift = width * (k - (len(sides) - 1) / 2)
        ax[0, 0].hist(s.points / 1000, bins=10, alpha=0.5, label=s.name)
        ax[0, 1].plot(s.per_ring.mean(0), marker=".", label=s.name)
        ax[0, 2].plot(s.coverage.mean(0), marker=".", label=s.name)
        ax[0, 3].step(RANGE_BINS[:-1], s.ranges, where="post", label=s.name)
        ax[1, 0].bar(np.arange(10) / 10 + shift / 10, s.intensity, width=width / 10, label=s.name)
        ax[1, 1].hist(s.ground, bins=np.linspace(0, 1, 21), alpha=0.5, label=s.name)
        ax[1, 2].bar(ids + shift, s.classes[1:], width=width, label=s.name)
        ax[1, 3].bar(ids + shift, s.beside[1:], width=width, label=s.name)
    for a in (ax[1, 2], ax[1, 3]):
        a.set_xticks(ids, tax.class_names[1:], rotation=90, fontsize=7)
    titles = ("points per scan (thousands)", "points per ring (0 = top beam)",
              "share of each ring's turn that returned", "share of points per range (m)",
              "intensity (share per decile)", "ground share of labeled points", "class share of labeled points",
              f"rays missing in gaps of <= {SHORT_GAP} beside each class")
    for a, title in zip(ax.flat, titles, strict=True):
        a.set_title(title, fontsize=10)
        a.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def _missing_maps(path: Path, sides: list[SideStats]) -> None:
    """Ring x azimuth maps of the share of scans with no point in each 1 deg bin (white: always returned)."""
    plt = _plt()
    fig, ax = plt.subplots(len(sides), 1, figsize=(14, 2.6 * len(sides)), squeeze=False)
    for a, s in zip(ax[:, 0], sides, strict=True):
        im = a.imshow(s.empty_bins, aspect="auto", cmap="Greys", vmin=0, vmax=1, interpolation="nearest",
                      extent=(0, 360, s.empty_bins.shape[0] - 0.5, -0.5))
        a.set_title(f"{s.name}: share of scans with no return (ring 0 = top; azimuth 0 = forward, 90 = left, "
                    f"180 = behind)", fontsize=10)
        a.set_ylabel("ring")
        a.set_xticks(np.arange(0, 361, 30))
    ax[-1, 0].set_xlabel("azimuth (deg)")
    fig.colorbar(im, ax=ax[:, 0].tolist(), shrink=0.8)
    _save(fig, path)


def _bevs(path: Path, sides: list[tuple[str, Path]]) -> None:
    from olsd_ros.viz.bev import save_panels, scan_bev

    tax, panels = KITTI.taxonomy, []
    for name, seq in sides:
        fid = SequenceReader(seq).frame_ids[0]
        scan = sk.read_scan(seq / "velodyne" / f"{fid:06d}.bin")
        label_path = seq / "labels" / f"{fid:06d}.label"
        labels = tax.to_learning(sk.read_point_labels(label_path, len(scan))) if label_path.is_file() else None
        panels.append((f"{name} scan", scan_bev(scan[:, :3], KITTI, tax, labels)))
    save_panels(path, panels, tax, KITTI)


def markdown(result: dict[str, Any]) -> str:
    """The summaries as a Markdown table (real | each synthetic group)."""
    names = [k for k in result if k != "sensor"]
    rows = [("scans", "scans", "{:d}"), ("points per scan (median)", "points_median", "{:,.0f}"),
            (f"rays that returned (points / {result['sensor']['beams']} x {result['sensor']['columns']})",
             "returned_share", "{:.0%}"),
            ("share of a ring's turn that returned (mean over rings)", "turn_returned", "{:.1%}"),
            ("... the top 8 beams", "turn_returned_top8", "{:.1%}"),
            ("... the lowest 8 beams", "turn_returned_lowest8", "{:.1%}"),
            ("rings without points", "empty_rings", "{:d}"),
            ("points per ring, coefficient of variation", "points_per_ring_cv", "{:.2f}"),
            ("turn returned per ring, coefficient of variation", "turn_returned_ring_cv", "{:.2f}"),
            ("median range (m)", "median_range_m", "{:.1f}"), ("points beyond 20 m", "share_beyond_20m", "{:.0%}"),
            ("ground share of labeled points", "ground_share", "{:.0%}"),
            ("median intensity decile", "intensity_median_decile", "{:d}")]
    lines = ["| | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    for title, key, fmt in rows:
        cells = ["-" if result[n].get(key) is None else fmt.format(result[n][key]) for n in names]
        lines.append(f"| {title} | " + " | ".join(cells) + " |")
    for c in BESIDE:
        cells = ["-" if not result[n].get("missing_beside") else f"{result[n]['missing_beside'][c]:.1%}"
                 for n in names]
        lines.append(f"| rays missing beside {c} (gaps of <= {SHORT_GAP}) | " + " | ".join(cells) + " |")
    tops = [", ".join(f"{k} {v:.0%}" for k, v in result[n]["top_classes"].items()) for n in names]
    lines.append("| most frequent classes | " + " | ".join(tops) + " |")
    real = result[names[0]].get("class_shares")
    if real:
        cells = ["-" if not result[n].get("class_shares") else f"{class_distance(real, result[n]['class_shares']):.2f}"
                 for n in names]
        lines.append(f"| class shares, total variation from {names[0]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


LOWER_BLOCK = -8.0  # deg: beams below it see the near ground, never the sky: the ones the car and its rack hide
REFERENCE = (-13.0, -8.0)  # deg: beams that see the ground 7-12 m out, clear of the body: their losses are the scene's
SHADOW_EMPTY = 0.8  # a lower beam's 1 deg bin empty in at least this share of the scans is in a shadow ...
SHADOW_MIN_DEG = 2  # ... if at least this many such bins run together


@dataclass
class BeamTable:
    """An HDL-64E measured from real scans (rings from the scan order), beams top first: elevations float [B]
    (deg, the median over all points of the ring), spread float [B] (deg, interquartile range), turn_returned
    float [B] (mean share of the ring's turn that returned), empty_bins float [B, AZ_BINS] (share of scans without
    a point in each 1 deg bin), body (the ego car's footprint fitted to those gaps), shadow ((beam, from, to) deg:
    the lower beams' runs of bins that are empty in most scans outside the body: the roof rack's fixtures),
    hidden float [B] (share of each beam's turn the body and shadow take), residual float [B] (a lower beam's
    loss they leave: 1 - turn_returned / (reference * (1 - hidden)), the reference the median turn_returned of
    the beams between -13 and -8 deg; 0 for the upper block, whose losses are sky and range)."""

    scans: int
    elevations: np.ndarray
    spread: np.ndarray
    turn_returned: np.ndarray
    empty_bins: np.ndarray
    body: EgoBody
    shadow: tuple[tuple[int, int, int], ...]
    hidden: np.ndarray
    residual: np.ndarray


def _fit_half(xy: tuple[np.ndarray, np.ndarray], target: np.ndarray, exponent: float) -> tuple[float, float]:
    """Grid search (0.02 m in length, 0.05 m in half width) of one half's footprint, least squares against the
    share of scans missing each cell (1 inside, the half's median outside)."""
    x, y = np.abs(xy[0]), np.abs(xy[1])
    bg = float(np.median(target))
    best = (np.inf, 0.0, 0.0)
    for length in np.arange(1.0, 3.0, 0.02):
        fx = (x / length) ** exponent
        for half in np.arange(0.3, 1.6, 0.05):
            pred = np.where(fx + (y / half) ** exponent <= 1.0, 1.0, bg)
            err = float(((pred - target) ** 2).sum())
            if err < best[0]:
                best = (err, round(float(length), 2), round(float(half), 2))
    return best[1], best[2]


def _runs(mask: np.ndarray, min_len: int) -> list[tuple[int, int]]:
    """[(start, stop)] of the runs of True in a bool row at least `min_len` long."""
    edges = np.diff(np.r_[0, mask.astype(int), 0])
    return [(int(a), int(b)) for a, b in zip(np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0], strict=True)
            if b - a >= min_len]


def measure_hdl64e(sequences: list[Path], scans: int = 10, drop: float = 0.73, exponent: float = 4.0) -> BeamTable:
    """The beam table, per-ring return shares, ego body and rack shadow of the real 64-beam scans in `sequences`
    (up to `scans` each). The body is fitted in the plane `drop` m below the sensor (0.73: KITTI's sensor 1.73 m
    up, hood and boot about 1 m up) to the lower beams' gaps, the front and back halves apart."""
    beams = 64
    elev: list[list[np.ndarray]] = [[] for _ in range(beams)]
    coverage, empty, count = [], np.zeros((beams, AZ_BINS)), 0
    for seq in sequences:
        for fid in SequenceReader(seq).frame_ids[:scans]:
            xyz = sk.read_scan(seq / "velodyne" / f"{fid:06d}.bin")[:, :3].astype(np.float64)
            ring = rings_by_order(xyz, beams)
            if ring is None:
                raise DataFormatError(f"{seq} scan {fid}: the scan order does not give {beams} rings")
            e = np.degrees(np.arctan2(xyz[:, 2], np.hypot(xyz[:, 0], xyz[:, 1])))
            bounds = np.r_[0, np.cumsum(np.bincount(ring, minlength=beams))]
            for b in range(beams):
                elev[b].append(e[bounds[b]:bounds[b + 1]])
            az = azimuth(xyz)
            coverage.append(ring_gaps(az, ring, beams)[0])
            hit = np.zeros((beams, AZ_BINS), bool)
            hit[ring, np.minimum((az * AZ_BINS / TWO_PI).astype(int), AZ_BINS - 1)] = True
            empty += ~hit
            count += 1
    if not count:
        raise DataFormatError(f"no scans in {[str(s) for s in sequences]}")
    pooled = [np.concatenate(e) for e in elev]
    elevations = np.array([np.median(e) for e in pooled])
    spread = np.array([np.subtract(*np.percentile(e, [75, 25])) for e in pooled])
    turn = np.mean(coverage, axis=0)
    empty /= count
    low = elevations < LOWER_BLOCK
    dist = drop / np.tan(np.radians(-elevations[low]))  # where each lower beam crosses the plane (m)
    th = (np.arange(AZ_BINS) + 0.5) * TWO_PI / AZ_BINS
    x, y = dist[:, None] * np.cos(th)[None], dist[:, None] * np.sin(th)[None]
    target = empty[low]
    front, half_front = _fit_half((x[x >= 0], y[x >= 0]), target[x >= 0], exponent)
    back, half_back = _fit_half((x[x < 0], y[x < 0]), target[x < 0], exponent)
    body = EgoBody(drop, front, back, half_front, half_back, exponent)
    bins = LidarConfig(tuple(elevations), AZ_BINS, 0.0, 1.0, 0.0, 0.0)
    centred = bins.directions() @ _rot_z(np.pi / AZ_BINS).T  # the rays through the bins' centres
    in_body = body.blocks(centred).reshape(beams, AZ_BINS)
    shadow = tuple((b, lo, hi) for b in np.nonzero(low)[0].tolist()
                   for lo, hi in _runs((empty[b] >= SHADOW_EMPTY) & ~in_body[b], SHADOW_MIN_DEG))
    fine = LidarConfig(tuple(elevations), 3600, 0.0, 1.0, 0.0, 0.0)
    hidden = ReturnModel(0.0, 0.0, 1.0, body, shadow).hidden(fine, fine.directions()).reshape(beams, -1).mean(1)
    ref = float(np.median(turn[(elevations > REFERENCE[0]) & (elevations < REFERENCE[1])]))
    residual = np.where(low, 1.0 - turn / (ref * np.maximum(1.0 - hidden, 1e-6)), 0.0)
    return BeamTable(count, elevations, spread, turn, empty, body, shadow, hidden, residual)


def _rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def beam_table_source(t: BeamTable) -> str:
    """The measured table as the Python constants of `olsd_ros.synth.lidar`, after a per-beam listing."""

    def rows(cells: list[str], per_line: int) -> str:
        return "\n".join("    " + ", ".join(cells[i:i + per_line]) + "," for i in range(0, len(cells), per_line))

    b = t.body
    lines = [f"# measured from {t.scans} real scans: beam | elevation (deg) | IQR (deg) | turn returned | "
             "hidden by body and shadow | residual loss"]
    lines += [f"#  {k:2d} | {t.elevations[k]:8.3f} | {t.spread[k]:.3f} | {t.turn_returned[k]:.3f} | "
              f"{t.hidden[k]:.3f} | {t.residual[k]:+.3f}" for k in range(len(t.elevations))]
    lines += ["KITTI_HDL64E_ELEVATIONS = (", rows([f"{v:.3f}" for v in t.elevations], 10), ")",
              "KITTI_HDL64E_TURN_RETURNED = (", rows([f"{v:.3f}" for v in t.turn_returned], 10), ")",
              f"KITTI_EGO_BODY = EgoBody(drop={b.drop}, front={b.front}, back={b.back}, half_front={b.half_front}, "
              f"half_back={b.half_back}, exponent={b.exponent})",
              "KITTI_RACK_SHADOW = (", rows([f"({k}, {lo}, {hi})" for k, lo, hi in t.shadow], 7), ")"]
    return "\n".join(lines)
