"""Observation is law: every voxel a scan point falls in is occupied, every ray-carved voxel is empty and labeled
hits keep their labels, in every conditioning mode, for `enforce_observation`, `CompletionPipeline.complete`,
the `olsd eval` predictor and the node (property tests over random scans, tiny trained models)."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from ros_helpers import ros_test_context

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.grid.observation import enforce_observation, fill_unseen
from olsd_ros.options import SamplingOptions
from olsd_ros.pipeline import CompletionPipeline
from olsd_ros.spec import KITTI
from olsd_ros.taxonomy import IGNORE

SLOW = settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture],
                derandomize=True)


def random_scan(seed: int, n: int, labeled: bool) -> tuple[np.ndarray, np.ndarray | None]:
    """float32 [n, 3] points (most inside the kitti volume, some outside, a dense patch), uint8 labels or None."""
    rng = np.random.default_rng(seed)
    pts = np.column_stack([rng.uniform(-5, 55, n), rng.uniform(-28, 28, n), rng.uniform(-2.5, 5, n)])
    cluster = rng.integers(0, n, n // 3)  # dense patches, as surfaces give
    pts[cluster] = pts[cluster[0]] + rng.normal(0, 0.3, (len(cluster), 3))
    labels = rng.integers(1, KITTI.num_classes, n).astype(np.uint8) if labeled else None
    return pts.astype(np.float32), labels


@st.composite
def scans(draw, labeled: bool | None = None) -> tuple[np.ndarray, np.ndarray | None]:
    with_labels = draw(st.booleans()) if labeled is None else labeled
    return random_scan(draw(st.integers(0, 2**31 - 1)), draw(st.integers(20, 300)), with_labels)


def assert_observed(grid: np.ndarray, points: np.ndarray, labels: np.ndarray | None, carved: bool = True) -> None:
    """grid uint8 [X, Y, Z] obeys the scan: hits occupied (labeled ones with their label), carved voxels empty."""
    hits = vz.occupancy(points, KITTI)
    assert hits.any()
    assert ((grid[hits] != 0) & (grid[hits] != IGNORE)).all(), "a hit voxel is empty or unlabeled in the output"
    if labels is not None:
        observed = vz.semantic_grid(points, labels, KITTI)
        labeled = (observed != 0) & (observed != IGNORE)
        assert np.array_equal(grid[labeled], observed[labeled]), "a labeled hit lost its label"
    if carved:
        free = carving.fine_tri_state(points, KITTI) == carving.FREE
        assert free.any() and not grid[free & ~hits].any(), "a ray-carved voxel is occupied in the output"


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.integers(0, 2**31 - 1), st.integers(1, 2), st.booleans())
def test_enforce_observation_pins_hits_and_carved_voxels_only(seed, samples, with_labels):
    rng = np.random.default_rng(seed)
    shape = (6, 5, 4)
    grids = torch.from_numpy(rng.choice([0, 0, 0, 3, 9, IGNORE], (samples, *shape)).astype(np.uint8))
    state = rng.integers(0, 3, shape).astype(np.uint8)
    hit_labels = rng.choice([0, 5, 11, IGNORE], shape).astype(np.uint8) if with_labels else None
    out = enforce_observation(grids, state, hit_labels).numpy()
    hits, free, unknown = state == carving.OCCUPIED, state == carving.FREE, state == carving.UNKNOWN
    for g, before in zip(out, grids.numpy(), strict=True):
        assert ((g[hits] != 0) & (g[hits] != IGNORE)).all()
        assert not g[free].any()
        assert np.array_equal(g[unknown], before[unknown])  # the model keeps what the scan did not see
        if hit_labels is not None:
            labeled = hits & (hit_labels != 0) & (hit_labels != IGNORE)
            assert np.array_equal(g[labeled], hit_labels[labeled])
        kept = hits & (before != 0) & (before != IGNORE)
        if hit_labels is not None:
            kept &= (hit_labels == 0) | (hit_labels == IGNORE)
        assert np.array_equal(g[kept], before[kept])  # an unlabeled hit keeps the class the model gave it


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.integers(0, 2**31 - 1), st.integers(1, 2))
def test_fill_unseen_fills_only_empty_uncarved_voxels(seed, samples):
    rng = np.random.default_rng(seed)
    shape = (6, 5, 4)
    grids = torch.from_numpy(rng.choice([0, 0, 3, 9], (samples, *shape)).astype(np.uint8))
    state = rng.integers(0, 3, shape).astype(np.uint8)
    other = rng.choice([0, 0, 5, 11], shape).astype(np.uint8)
    before = enforce_observation(grids, state)
    out, mask = fill_unseen(before, state, other)
    out, filled = out.numpy(), (before.numpy() == 0) & (state != carving.FREE) & (other != 0)
    assert filled.any() and np.array_equal(mask.numpy(), filled)
    for g, b in zip(out, before.numpy(), strict=True):
        assert not g[state == carving.FREE].any()  # carving still holds
        assert np.array_equal(g[b != 0], b[b != 0])  # nothing occupied changes class
    assert np.array_equal(out[filled], np.broadcast_to(other, out.shape)[filled])
    assert np.array_equal(out[~filled], before.numpy()[~filled])


def test_unlabeled_empty_hit_takes_a_neighbouring_class():
    grids = torch.zeros(1, 5, 5, 3, dtype=torch.uint8)
    grids[0, 1, 1, 1] = 7
    state = np.zeros((5, 5, 3), np.uint8)
    state[2, 2, 1] = state[4, 4, 0] = carving.OCCUPIED
    out = enforce_observation(grids, state)[0]
    assert out[2, 2, 1] == 7 and out[1, 1, 1] == 7  # grown from the neighbour
    assert out[4, 4, 0] == 7  # 3 voxels away: within reach


@pytest.fixture(scope="module")
def pipeline(tiny_models):
    return CompletionPipeline.from_pretrained(tiny_models, "cpu")


@pytest.mark.parametrize("conditioning", ["learned", "blend", "both"])
@SLOW
@given(scan=scans())
def test_complete_obeys_the_observation(pipeline, conditioning, scan):
    points, labels = scan
    result = pipeline.complete(points, labels, SamplingOptions(2, 2, seed=1, conditioning=conditioning))
    assert_observed(result.grid, points, labels)
    assert result.visibility is not None and (result.visibility == carving.OCCUPIED).sum() == \
        vz.occupancy(points, KITTI).sum()


@SLOW
@given(scan=scans(labeled=False))
def test_geometry_only_hits_are_occupied_with_or_without_the_front_end(pipeline, scan):
    points, _ = scan
    for segment in (True, False):
        result = pipeline.complete(points, None, SamplingOptions(2, 2, seed=0), segment=segment)
        assert_observed(result.grid, points, None)
        assert any("segmentation front end" in n for n in result.notes) == segment


@SLOW
@given(scan=scans(labeled=False))
def test_occupied_mask_mode_pins_hits(pipeline, scan):
    points, _ = scan
    assert_observed(pipeline.complete(points, None, SamplingOptions(2, 2, "occupied")).grid, points, None, carved=False)


@SLOW
@given(scan=scans())
def test_eval_predictor_obeys_the_observation(tiny_models, tmp_path, scan):
    from olsd_ros.eval.predictors import make_predictor
    from olsd_ros.eval.settings import EvalSettings

    points, labels = scan
    predictor = make_predictor(EvalSettings(str(tmp_path), str(tmp_path / "out"), model=str(tiny_models),
                                            structure_steps=2, latent_steps=2, device="cpu"))
    assert_observed(predictor.predict(points, labels).grid, points, labels)


def test_old_model_dir_blends_and_refuses_learned_conditioning(tiny_models):
    from olsd_ros.errors import OlsdError

    old = CompletionPipeline.from_pretrained(tiny_models.parent / "models_blend", "cpu")
    assert old.conditioning("auto") == "blend" and old.segmenter is None
    points, _ = random_scan(3, 200, labeled=False)
    result = old.complete(points, None, SamplingOptions(2, 2))
    assert any("structure model not scan-conditioned" in n for n in result.notes)
    assert any("latent model not scan-conditioned" in n for n in result.notes)
    assert old.latent_conditioning("learned") == "blend"
    assert_observed(result.grid, points, None)
    with pytest.raises(OlsdError, match="scan-conditioned structure model"):
        old.complete(points, None, SamplingOptions(2, 2, conditioning="learned"))


@pytest.fixture(scope="module")
def ros_context():
    with ros_test_context(150 + os.getpid() % 50) as context:
        yield context


@pytest.fixture(scope="module")
def node(ros_context, pipeline):
    from olsd_ros.node.completion_node import CompletionNode

    node = CompletionNode(lambda model_dir, device: pipeline, context=ros_context,
                          namespace=f"/olsd_obs_{os.getpid()}")
    published: list = []
    node._completed_pub.publish = published.append  # capture the output without a DDS round trip
    node.published = published
    yield node
    node.close()
    node.destroy_node()


@SLOW
@given(scan=scans())
def test_node_output_obeys_the_observation(node, scan):
    from std_msgs.msg import Header

    from olsd_ros.node.completion_node import Job

    points, labels = scan
    raw = None if labels is None else np.asarray(KITTI.taxonomy.to_raw(labels), np.uint32)
    intensity = np.zeros((len(points), 1), np.float32)
    msg = pc2.pack_columns(pc2.kitti_columns(np.concatenate([points, intensity], axis=1), raw))
    before = len(node.published)
    node._process(Job(pc2_to_ros(msg, Header(frame_id="velodyne")), time.monotonic(), node._generation))
    assert len(node.published) == before + 1
    out = node.published[-1]
    xyz = pc2.cloud_to_array(out)
    grid = np.zeros(KITTI.grid, np.uint8)
    idx, keep = vz.voxel_indices(xyz, KITTI)
    grid[tuple(idx.T)] = pc2.cloud_to_array(out, ("label",), np.uint8)[keep, 0]
    assert_observed(grid, points, labels)


def pc2_to_ros(cloud: pc2.PointCloud, header):
    from olsd_ros.node.messages import to_ros_cloud

    return to_ros_cloud(cloud, header)
