"""A short soak (`olsd soak`, olsd_ros/node/soak.py): real scans at 10 Hz over DDS into a `completion_node` process
with tiny models; the node keeps answering, counts its drops, and its memory stays flat after warm-up."""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest

from olsd_ros.node import soak
from olsd_ros.node.process import large_data_profile

pytestmark = pytest.mark.slow  # DDS: `make test-all`

DOMAIN_ID = 230 + os.getpid() % 2  # test_node 1..100, test_node_process 101..201, hostile 202..204, replay 205..229
COUNT, RATE_HZ, WARMUP = 100, 10.0, 30
DRAIN_S = 30.0
"""Wait this long for the answer to the last scan: the scan in flight and then that one, 1.5..5 s each here."""
MMAP_THRESHOLD = {"MALLOC_MMAP_THRESHOLD_": "131072"}
"""The node runs with glibc's mmap threshold fixed at its 128 KiB default, so a freed scan-sized buffer goes back
to the OS at once. With glibc's dynamic threshold the RSS floor ratchets up to ~670 MB (~370 MB fixed) over the
first ~15 completions (~250 scans at 10 Hz with these models) and only then plateaus: a 100-scan run would
measure that settling, not a leak. Measured on the busy 2-core box: +4..8 MB from scan 30 to 100 (three runs), against
+78 MB from scan 30 to 100 with the dynamic threshold."""
RSS_GROWTH_BOUND_MB = 50.0
"""Six times the largest measured growth; a leak of 1 MB per received scan (70 MB here) would exceed it."""


@pytest.fixture(scope="module")
def models(tiny_models) -> Path:
    return tiny_models


def test_short_soak_keeps_serving_with_flat_memory(models, tmp_path, monkeypatch):
    monkeypatch.setenv("FASTRTPS_DEFAULT_PROFILES_FILE", str(large_data_profile()))
    cfg = soak.Config(models, count=COUNT, rate_hz=RATE_HZ, steps=2, warmup=WARMUP, sample_s=1.0, drain_s=DRAIN_S,
                      domain=DOMAIN_ID, log=tmp_path / "node.log", progress=False, node_env=MMAP_THRESHOLD)
    measured = soak.run(cfg)
    stats = soak.summary(measured, WARMUP)
    print(f"\n{stats}")
    assert measured.node_exit == 0 and not measured.interrupted and measured.sent == COUNT
    assert measured.last_answered and stats["answered"] >= 2, "the node stopped answering"
    node = {k: int(float(v)) for k, v in stats["node"].items()}
    assert node["pipeline errors"] == 0 and node["rejected"] == 0
    assert node["scans received"] >= 0.9 * COUNT and node["scans processed"] >= stats["answered"]
    assert 0 <= node["scans received"] - node["scans processed"] - node["queue drops"] <= 1  # at most one in flight
    # every completion is fused at its pose (a few at the start may precede the odometry's discovery)
    assert node["scans processed"] - 3 <= node["fused scans"] <= node["scans processed"] and node["fused scans"] >= 1
    assert stats["rss_growth_mb"] < RSS_GROWTH_BOUND_MB, stats
    assert all(math.isfinite(stats["latency_ms"][p]) for p in ("p50", "p90", "p99"))


def test_summary_growth_slope_percentiles_and_drops():
    samples = [soak.Sample(t, sent, sent // 10, 300.0 + sent / 10, 400.0 + sent) for t, sent in
               enumerate(range(0, 501, 50))]
    measured = soak.Measured(samples, latencies_ms=[float(v) for v in range(1, 101)], sent=500)
    stats = soak.summary(measured, warmup=100)
    assert stats["rss_after_warmup_mb"] == 310.0 and stats["rss_growth_mb"] == pytest.approx(40.0)  # of the floor
    assert stats["rss_peak_mb"] == 900.0
    assert stats["rss_slope_mb_per_100_scans"] == pytest.approx(10.0)
    assert stats["latency_ms"]["p50"] == pytest.approx(50.5) and stats["latency_ms"]["p99"] == pytest.approx(99.01)
    assert (stats["answered"], stats["drops"]) == (100, 400)


def test_rss_of_this_process_is_read_from_proc():
    import resource

    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    assert 10 < soak.rss_mb(os.getpid()) <= peak_mb + 1
