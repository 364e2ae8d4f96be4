"""The one scan clean-up (grid/clean.py) and that every path uses it the same way."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from olsd_ros.grid.clean import EMPTY, MIN_RANGE, NON_FINITE, OUT_OF_RANGE, ScanError, clean_points, usable
from olsd_ros.options import SamplingOptions


def test_clean_points_keeps_finite_points_in_range_and_counts_the_rest():
    pts = np.array([[1.0, 0, 0], [np.nan, 0, 0], [0, 0, 0], [90.0, 0, 0], [3.0, 4.0, 0.0], [0, 0, np.inf]])
    clean = clean_points(pts, 80.0)
    np.testing.assert_array_equal(clean.keep, [True, False, False, False, True, False])
    np.testing.assert_array_equal(clean.xyz, [[1.0, 0, 0], [3.0, 4.0, 0.0]])
    assert (clean.non_finite, clean.out_of_range) == (2, 2)
    assert clean.notes() == ["dropped 2 non-finite points",
                             "dropped 2 points beyond max_range, within min_range or at the sensor"]
    assert clean_points(pts, 0.0).keep.sum() == 3  # max_range 0: no limit (the node's convention)
    assert clean_points(pts, np.inf).keep.sum() == 3
    np.testing.assert_array_equal(clean_points(pts, 0.0, z_limits=(-0.5, 0.5)).keep,
                                  [True, False, False, True, True, False])
    with pytest.raises(ScanError) as info:
        clean_points(pts, 0.0, z_limits=(1.0, 2.0))
    assert info.value.reason == OUT_OF_RANGE


@pytest.mark.parametrize(("points", "reason"), [
    (np.zeros((0, 3)), EMPTY),
    (np.full((4, 3), np.nan), NON_FINITE),
    (np.array([[100.0, 0, 0], [0, 0, MIN_RANGE / 2]]), OUT_OF_RANGE),
])
def test_clean_points_refuses_scans_with_nothing_usable(points, reason):
    with pytest.raises(ScanError) as info:
        clean_points(points, 80.0)
    assert info.value.reason == reason


def test_min_range_drops_the_near_returns_of_the_robot_body():
    pts = np.array([[0.5, 0, 0], [0.0, 1.1, 0.0], [1.3, 0, 0], [0, 0, 0], [5.0, 0, 0]])
    clean = clean_points(pts, 0.0, min_range=1.2)
    np.testing.assert_array_equal(clean.keep, [False, False, True, False, True])
    assert clean.out_of_range == 3
    np.testing.assert_array_equal(usable(pts, 0.0, 1.2), clean.keep)
    assert clean_points(pts, 0.0).keep.sum() == 4  # min_range 0: only the origin placeholder goes
    with pytest.raises(ScanError, match="within min_range 10.0 m") as info:
        clean_points(pts, 0.0, min_range=10.0)
    assert info.value.reason == OUT_OF_RANGE


def test_usable_is_the_mask_clean_points_keeps():
    rng = np.random.default_rng(0)
    pts = rng.normal(0, 50, size=(500, 3))
    pts[rng.random(500) < 0.1] = np.nan
    np.testing.assert_array_equal(usable(pts, 60.0), clean_points(pts, 60.0).keep)


def test_every_path_drops_the_same_points(tiny_models):
    """The pipeline, the scan baseline of `olsd eval` and the node's input stage keep exactly the same points."""
    from olsd_ros.data import pointcloud2 as pc2
    from olsd_ros.eval.predictors import ScanBaseline
    from olsd_ros.eval.settings import EvalSettings
    from olsd_ros.grid import voxelize as vz
    from olsd_ros.node.scan_input import prepare
    from olsd_ros.pipeline import CompletionPipeline
    from olsd_ros.spec import get_spec

    spec = get_spec("kitti")
    rng = np.random.default_rng(1)
    pts = np.c_[rng.uniform(0.5, 60, 400), rng.uniform(-20, 20, 400), rng.uniform(-1.5, 2, 400)].astype(np.float32)
    pts[::17] = np.nan
    pts[::23] = 0.0
    want = vz.occupancy(pts[usable(pts, 30.0)], spec)
    pipeline = CompletionPipeline.from_pretrained(tiny_models, "cpu")
    result = pipeline.complete(pts, None, SamplingOptions(1, 1), max_range=30.0)
    np.testing.assert_array_equal(result.observed > 0, want)
    scan = ScanBaseline(EvalSettings("in", "out", preset="kitti", max_range=30.0)).predict(pts, None)
    np.testing.assert_array_equal(scan.grid > 0, want)
    cloud = pc2.pack_columns(pc2.kitti_columns(np.c_[pts, np.zeros(len(pts), np.float32)]))
    msg = SimpleNamespace(**vars(cloud), header=SimpleNamespace(frame_id="velodyne"))  # a message without rclpy
    node_points = prepare(msg, spec, False, 30.0).points
    np.testing.assert_array_equal(vz.occupancy(node_points, spec), want)

