"""A real 32-ring driver message measured, and synthetic scans of a sensor set beside it.

`olsd sim-vs-real --cloud MSG --ring-table` prints the beam table of `olsd_ros.synth.lidar.ring32_measured`;
`olsd sim-vs-real --cloud MSG --synthetic SEQ... --out DIR` compares. MSG is one CDR-serialized
sensor_msgs/PointCloud2 (as a rosbag2 stores a payload) with a `ring` field, like
../shared/data/pointcloud2_real/dds_message.bin.

Both sides are measured the same way, from the points that returned: each point's ring (the real message's
`ring` field; a synthetic scan's ring from its scan order, `sim_real.ring_gaps`), and the azimuth gaps between
a ring's neighbouring points, which give its missing rays. A gap of one ray is a lone miss (random dropout); a
longer gap is a run (nothing within range in that direction: sky, open space; or a whole dark or glossy
surface). Per ring: the median elevation, the share of its turn that returned; per scan: points, lone-miss and
run shares of the rays, the range distribution, and the near field: the share of returns within NEAR_M of the
sensor and the share of the turn (10-degree sectors) where most returns are that near (the platform the sensor
sits on, or a person or wall at arm's length), with the range distribution of the returns beyond it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from olsd_ros.bench.sim_real import azimuth, ring_gaps, ring_of, rings_by_order
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.sequence import SequenceReader
from olsd_ros.errors import DataFormatError
from olsd_ros.synth.lidar import LidarConfig

NO_RETURN = 1e-3  # m: a driver writes the rays that returned nothing at the origin
RANGE_PCT = (5, 25, 50, 75, 95)
NEAR_M = 1.5  # m: a return this near is the sensor's own platform or something at arm's length
SECTOR_DEG = 10.0


@dataclass(frozen=True)
class RingStats:
    """One side's measurements; `elevations` and `turn_returned` per ring (top first), the rest per scan
    (medians over scans)."""

    name: str
    scans: int
    points: float
    elevations: np.ndarray      # [B] deg, median over each ring's points
    turn_returned: np.ndarray   # [B] share of each ring's turn that returned
    lone: float                 # share of the rays missing alone (a gap of one ray between two returns)
    runs: float                 # share of the rays missing in runs of two or more
    run_median: float           # rays in a run, median over runs
    range_pct: np.ndarray       # [len(RANGE_PCT)] m
    near: float                 # share of the returns within NEAR_M
    near_turn: float            # share of the SECTOR_DEG sectors where more than half the returns are within NEAR_M
    far_range_pct: np.ndarray   # [len(RANGE_PCT)] m, of the returns beyond NEAR_M


def near_field(xyz: np.ndarray) -> tuple[float, float, np.ndarray]:
    """(share of the points xyz [N, 3] within NEAR_M, share of the turn mostly that near, range percentiles of
    the points beyond NEAR_M [len(RANGE_PCT)] m)."""
    rng = np.linalg.norm(xyz, axis=1)
    near = rng < NEAR_M
    sector = np.floor(np.degrees(azimuth(xyz)) / SECTOR_DEG).astype(np.int64) % int(360 / SECTOR_DEG)
    count = np.bincount(sector, minlength=int(360 / SECTOR_DEG))
    near_count = np.bincount(sector, weights=near, minlength=len(count))
    far = np.percentile(rng[~near], RANGE_PCT) if (~near).any() else np.full(len(RANGE_PCT), np.nan)
    return float(near.mean()), float(np.mean(near_count > 0.5 * np.maximum(count, 1))), far


def read_cloud(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(xyz float64 [N, 3] of the distinct points that returned, ring int [N]) of one CDR PointCloud2 message.

    A dual-return driver writes two echoes per ray and repeats the one echo of a ray that has only one (the
    message in ../shared: 1000 azimuths x 2 echoes x 32 rings, 95.6% of the pairs identical): repeats are
    dropped, so a ray counts once."""
    from olsd_ros.data import pointcloud2 as pc2
    from olsd_ros.data.rosbag_messages import typestore

    try:
        msg = typestore().deserialize_cdr(Path(path).read_bytes(), "sensor_msgs/msg/PointCloud2")
    except FileNotFoundError:
        raise DataFormatError(f"{path}: no such file (give one CDR-serialized sensor_msgs/PointCloud2)") from None
    except Exception as exc:  # rosbags raises several kinds on a payload that is not a PointCloud2
        raise DataFormatError(f"{path}: not a CDR-serialized sensor_msgs/PointCloud2 ({exc})") from None
    if "ring" not in {f.name for f in msg.fields}:
        raise DataFormatError(f"{path}: the cloud has no `ring` field; measuring rings needs a driver that writes it")
    xyz = pc2.read_points(msg).xyz.astype(np.float64)
    ring = pc2.cloud_to_array(msg, ("ring",), np.float64)[:, 0].astype(np.int64)
    keep = np.isfinite(xyz).all(axis=1) & (np.linalg.norm(xyz, axis=1) > NO_RETURN)
    rows = np.unique(np.c_[ring[keep], xyz[keep]], axis=0)
    return rows[:, 1:], rows[:, 0].astype(np.int64)


def _scan_gaps(xyz: np.ndarray, ring: np.ndarray, beams: int) -> tuple[np.ndarray, np.ndarray]:
    """(turn returned float [B], missing rays of each gap float [G > 0]) of one scan."""
    coverage, _, missing = ring_gaps(azimuth(xyz), ring, beams)
    return coverage, missing[missing > 0.5]


def measure(name: str, scans: list[tuple[np.ndarray, np.ndarray]], beams: int, columns: int) -> RingStats:
    """RingStats of scans given as (xyz [N, 3], ring [N]) of a `beams` x `columns` sensor."""
    if not scans:
        raise DataFormatError(f"{name}: no scans to measure")
    cover, lone, runs, lengths, points = [], [], [], [], []
    for xyz, ring in scans:
        coverage, gaps = _scan_gaps(xyz, ring, beams)
        rays = np.rint(gaps)
        cover.append(coverage)
        lone.append(float((rays == 1).sum()) / (beams * columns))
        runs.append(float(rays[rays >= 2].sum()) / (beams * columns))
        lengths.append(rays[rays >= 2])
        points.append(len(xyz))
    xyz, ring = (np.concatenate(parts) for parts in zip(*scans, strict=True))
    elev = np.degrees(np.arctan2(xyz[:, 2], np.hypot(xyz[:, 0], xyz[:, 1])))
    elevations = np.array([np.median(elev[ring == b]) if (ring == b).any() else np.nan for b in range(beams)])
    run_lengths = np.concatenate(lengths)
    near = [near_field(x) for x, _ in scans]
    return RingStats(name, len(scans), float(np.median(points)), elevations, np.mean(cover, axis=0),
                     float(np.median(lone)), float(np.median(runs)),
                     float(np.median(run_lengths)) if len(run_lengths) else 0.0,
                     np.percentile(np.linalg.norm(xyz, axis=1), RANGE_PCT),
                     float(np.median([n[0] for n in near])), float(np.median([n[1] for n in near])),
                     np.nanmedian([n[2] for n in near], axis=0))


def synthetic_scans(sequences: list[Path], lidar: LidarConfig, limit: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """(xyz, ring) of up to `limit` scans per synthetic sequence (rings from the scan order, else elevation)."""
    out = []
    for seq in sequences:
        reader = SequenceReader(seq)
        for fid in reader.frame_ids[:limit]:
            xyz = sk.read_scan(seq / "velodyne" / f"{fid:06d}.bin")[:, :3].astype(np.float64)
            ring = rings_by_order(xyz, len(lidar.elevations))
            out.append((xyz, ring if ring is not None else ring_of(xyz, lidar)))
    return out


def summary(s: RingStats) -> dict[str, Any]:
    return {"scans": s.scans, "points_median": s.points, "turn_returned": float(s.turn_returned.mean()),
            "turn_returned_top8": float(s.turn_returned[:8].mean()),
            "turn_returned_lowest8": float(s.turn_returned[-8:].mean()),
            "lone_missing_share": s.lone, "run_missing_share": s.runs, "run_median_rays": s.run_median,
            "range_pct_m": {str(p): float(v) for p, v in zip(RANGE_PCT, s.range_pct, strict=True)},
            "near_share": s.near, "near_turn": s.near_turn,
            "far_range_pct_m": {str(p): float(v) for p, v in zip(RANGE_PCT, s.far_range_pct, strict=True)},
            "elevations_deg": [round(float(v), 3) for v in s.elevations],
            "turn_returned_per_ring": [round(float(v), 3) for v in s.turn_returned]}


def compare(cloud: Path, groups: list[tuple[str, list[Path]]], lidar: LidarConfig, out: Path,
            limit: int = 10) -> dict[str, Any]:
    """The real message against each synthetic group of `lidar`'s scans; writes OUT/ring_sensor.json and
    OUT/ring_sensor.png (per-ring elevation and turn returned)."""
    beams, columns = len(lidar.elevations), lidar.columns
    sides = [measure("real", [read_cloud(cloud)], beams, columns)]
    sides += [measure(n, synthetic_scans(seqs, lidar, limit), beams, columns) for n, seqs in groups]
    result = {"sensor": {"beams": beams, "columns": columns}, **{s.name: summary(s) for s in sides}}
    out.mkdir(parents=True, exist_ok=True)
    (out / "ring_sensor.json").write_text(json.dumps(result, indent=1))
    _figure(out / "ring_sensor.png", sides)
    return result


def _figure(path: Path, sides: list[RingStats]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for s in sides:
        axes[0].plot(s.elevations, marker=".", label=s.name)
        axes[1].plot(s.turn_returned, marker=".", label=s.name)
    axes[0].set(xlabel="ring (top first)", ylabel="median elevation (deg)")
    axes[1].set(xlabel="ring (top first)", ylabel="share of the turn that returned", ylim=(0, 1.02))
    axes[1].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def markdown(result: dict[str, Any]) -> str:
    names = [k for k in result if k != "sensor"]
    rows = [("points per scan (median)", "points_median", "{:,.0f}"),
            ("share of a ring's turn that returned (mean over rings)", "turn_returned", "{:.1%}"),
            ("... the top 8 rings", "turn_returned_top8", "{:.1%}"),
            ("... the lowest 8 rings", "turn_returned_lowest8", "{:.1%}"),
            ("rays missing alone (gap of one ray)", "lone_missing_share", "{:.2%}"),
            ("rays missing in runs (two or more)", "run_missing_share", "{:.1%}"),
            ("rays in a run (median)", "run_median_rays", "{:.0f}"),
            (f"returns within {NEAR_M} m", "near_share", "{:.1%}"),
            (f"share of the turn where most returns are within {NEAR_M} m", "near_turn", "{:.0%}")]
    lines = ["| | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    lines += [f"| {t} | " + " | ".join(fmt.format(result[n][k]) for n in names) + " |" for t, k, fmt in rows]
    for p in RANGE_PCT:
        lines.append(f"| range, {p}th percentile (m) | "
                     + " | ".join(f"{result[n]['range_pct_m'][str(p)]:.1f}" for n in names) + " |")
    lines.append(f"| range beyond {NEAR_M} m, " + " / ".join(f"{p}" for p in RANGE_PCT) + "th percentile (m) | "
                 + " | ".join(" / ".join(f"{result[n]['far_range_pct_m'][str(p)]:.1f}" for p in RANGE_PCT)
                              for n in names) + " |")
    return "\n".join(lines)


def ring_table_source(s: RingStats) -> str:
    """The measured table as `olsd_ros.synth.lidar` holds it."""
    def block(values: np.ndarray) -> str:
        cells = [f"{v:.3f}" for v in values]
        return "\n".join("    " + ", ".join(cells[i:i + 10]) + "," for i in range(0, len(cells), 10))

    return (f"# {s.points:,.0f} points; rays missing alone {s.lone:.2%}, in runs {s.runs:.1%} "
            f"(median run {s.run_median:.0f} rays)\n"
            f"RING32_ELEVATIONS = (\n{block(s.elevations)}\n)\nRING32_TURN_RETURNED = (\n{block(s.turn_returned)}\n)")
