"""The fused map (olsd_ros.fusion): exact placement, observation outweighing completion, clearing, class votes,
a bounded window that follows the sensor, and the pose gate."""

from __future__ import annotations

import numpy as np
import pytest

from olsd_ros.errors import OlsdError
from olsd_ros.fusion.pose_buffer import PoseBuffer
from olsd_ros.fusion.pose_gate import FUSE, RESET, SKIP, PoseGate, rigid
from olsd_ros.fusion.voxel_map import FusedMap, FusionConfig
from olsd_ros.grid.carving import FREE, OCCUPIED, UNKNOWN
from olsd_ros.spec import get_spec
from olsd_ros.taxonomy import IGNORE
from olsd_ros.transforms import offset_matrix

KITTI = get_spec("kitti")
SMALL = FusionConfig(size=(128, 128, 40), recentre_m=10.0)  # 25.6 m: light tests


def yaw_pose(yaw: float, t=(0.0, 0.0, 0.0)) -> np.ndarray:
    pose = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    pose[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    pose[:3, 3] = t
    return pose


def scene(rng: np.random.Generator, share: float = 0.03) -> tuple[np.ndarray, np.ndarray]:
    grid = np.where(rng.random(KITTI.grid) < share, rng.integers(1, 20, KITTI.grid), 0).astype(np.uint8)
    return grid, np.where(grid > 0, OCCUPIED, FREE).astype(np.uint8)


def one_voxel(index: tuple[int, int, int], label: int, state: int) -> tuple[np.ndarray, np.ndarray]:
    grid, vis = np.zeros(KITTI.grid, np.uint8), np.full(KITTI.grid, UNKNOWN, np.uint8)
    grid[index], vis[index] = label, state
    return grid, vis


def sensor_lower() -> np.ndarray:
    return np.rint(KITTI.lower / 0.2).astype(np.int64)


def test_identity_pose_places_the_grid_exactly():
    grid, vis = scene(np.random.default_rng(0))
    fused = FusedMap(KITTI)
    assert fused.integrate(grid, vis, np.eye(4)) == grid.size
    labels, known = fused.dense(sensor_lower(), KITTI.grid)
    np.testing.assert_array_equal(labels, grid)
    assert known.all() and not fused.dense(sensor_lower() - 1000, KITTI.grid)[1].any()
    v = fused.voxels()
    assert len(v.xyz) == (grid > 0).sum() and np.isin(v.labels, np.arange(1, 20)).all()
    assert (v.confidence > 0).all() and (v.confidence < 1).all()


@pytest.mark.parametrize("quarter", [1, 2, 3])
def test_quarter_turns_move_each_voxel_to_its_rotated_place(quarter):
    grid, vis = one_voxel((40, 200, 12), 7, OCCUPIED)
    yaw = quarter * np.pi / 2
    fused = FusedMap(KITTI)
    fused.integrate(grid, vis, yaw_pose(yaw, (1.0, -2.0, 0.4)))
    v = fused.voxels()
    centre = KITTI.voxel_centers(np.array([[40, 200, 12]]))[0]
    expected = yaw_pose(yaw, (1.0, -2.0, 0.4))[:3] @ np.append(centre, 1.0)
    assert len(v.xyz) == 1 and v.labels[0] == 7
    np.testing.assert_allclose(v.xyz[0], expected, atol=1e-4)


def test_any_yaw_keeps_surfaces_without_holes():
    grid, vis = scene(np.random.default_rng(1), share=0.02)
    fused = FusedMap(KITTI)
    fused.integrate(grid, vis, yaw_pose(0.6, (3.0, 1.0, 0.1)))
    assert abs(len(fused.voxels().xyz) / (grid > 0).sum() - 1) < 0.03  # resampling at 0.6 rad: a few % at most


def test_observed_free_clears_what_was_completed_but_weak_completion_does_not_erase_a_hit():
    index = (100, 128, 10)
    fused = FusedMap(KITTI)
    fused.integrate(*one_voxel(index, 9, UNKNOWN), np.eye(4))  # completed, not seen
    assert len(fused.voxels().xyz) == 1
    fused.integrate(*one_voxel(index, 0, FREE), np.eye(4))  # a later ray crosses it
    assert len(fused.voxels().xyz) == 0

    fused.reset()
    fused.integrate(*one_voxel(index, 9, OCCUPIED), np.eye(4))  # seen
    for _ in range(5):  # five later completions call it empty, without seeing it
        fused.integrate(*one_voxel(index, 0, UNKNOWN), np.eye(4))
    v = fused.voxels()
    assert len(v.xyz) == 1 and v.labels[0] == 9


def test_an_observed_class_outvotes_completed_ones_and_confidence_scales_completion():
    index = (60, 100, 8)
    fused = FusedMap(KITTI)
    fused.integrate(*one_voxel(index, 9, OCCUPIED), np.eye(4))
    fused.integrate(*one_voxel(index, 11, UNKNOWN), np.eye(4))
    fused.integrate(*one_voxel(index, 11, UNKNOWN), np.eye(4))
    assert fused.voxels().labels.tolist() == [9]  # 2.0 (hit) > 2 x 0.7 (completed)
    for _ in range(2):
        fused.integrate(*one_voxel(index, 11, UNKNOWN), np.eye(4))
    assert fused.voxels().labels.tolist() == [11]  # 4 x 0.7 > 2.0

    low, full = FusedMap(KITTI), FusedMap(KITTI)
    grid, vis = one_voxel(index, 5, UNKNOWN)
    low.integrate(grid, vis, np.eye(4), confidence=np.full(KITTI.grid, 0.5, np.float32))
    full.integrate(grid, vis, np.eye(4))
    assert low.logodds.max() * 2 == pytest.approx(full.logodds.max(), abs=1) and full.logodds.max() == 700
    assert low.logodds.min() * 2 == pytest.approx(full.logodds.min(), abs=1) and full.logodds.min() == -200


def test_hit_without_class_is_occupied_with_unknown_class():
    fused = FusedMap(KITTI)
    fused.integrate(*one_voxel((10, 10, 10), IGNORE, OCCUPIED), np.eye(4))
    assert fused.dense(sensor_lower(), KITTI.grid)[0][10, 10, 10] == IGNORE


def test_window_follows_the_sensor_and_memory_stays_bounded():
    grid, vis = one_voxel((5, 128, 10), 3, OCCUPIED)  # 1.1 m ahead of the sensor
    fused = FusedMap(KITTI, SMALL)
    nbytes = fused.logodds.nbytes + fused.label.nbytes + fused.vote.nbytes
    assert nbytes == SMALL.nbytes
    marks = []
    for step in range(200):  # 1 km east in 5 m steps
        fused.integrate(grid, vis, yaw_pose(0.0, (5.0 * step, 0.0, 0.0)))
        marks.append(5.0 * step + 1.1)
        lower, upper = fused.bounds()
        assert lower[0] <= 5.0 * step <= upper[0]
    kept = fused.voxels()
    assert fused.logodds.nbytes + fused.label.nbytes + fused.vote.nbytes == nbytes
    window = SMALL.size[0] * SMALL.voxel
    inside = [m for m in marks if m >= fused.bounds()[0][0]]
    assert 0 < len(kept.xyz) == len(inside) < window / 5 + 1  # old marks are forgotten, the recent ones kept
    np.testing.assert_allclose(np.sort(kept.xyz[:, 0]), np.array(inside), atol=0.1 + 1e-4)


def test_bad_input_is_refused():
    fused = FusedMap(KITTI)
    with pytest.raises(OlsdError, match="finite 4x4"):
        fused.integrate(np.zeros(KITTI.grid, np.uint8), None, np.full((4, 4), np.nan))
    with pytest.raises(OlsdError, match="empty"):
        fused.bounds()
    with pytest.raises(OlsdError, match="clamp"):
        FusedMap(KITTI, FusionConfig(clamp=100.0))


def test_pose_gate_skips_backwards_and_broken_poses_and_resets_at_a_teleport():
    gate = PoseGate(max_speed=40.0, slack_m=2.0)
    assert gate.check(10**9, np.eye(4)).action == FUSE
    gate.accept(10**9, np.eye(4))
    assert gate.check(10**9, np.eye(4)).action == SKIP  # same stamp
    back = gate.check(5 * 10**8, np.eye(4))
    assert back.action == SKIP and "backwards" in back.reason
    assert gate.check(11 * 10**8, yaw_pose(0.3, (5.0, 0.0, 0.0))).action == FUSE  # 5 m in 0.1 s: 4 + 2 m allowed
    jump = gate.check(11 * 10**8, yaw_pose(0.0, (50.0, 0.0, 0.0)))
    assert jump.action == RESET and "50.0 m" in jump.reason
    scaled = np.eye(4) * 2
    scaled[3, 3] = 1
    assert gate.check(2 * 10**9, scaled).action == SKIP and not rigid(scaled)
    assert rigid(yaw_pose(1.0, (3, 4, 5))) and not rigid(np.full((4, 4), np.inf))


def test_pose_buffer_interpolates_inside_and_refuses_outside_or_across_a_gap():
    buf = PoseBuffer(capacity=3, max_gap_s=0.5)
    assert buf.pose_at(0)[1] == "no odometry received yet"
    buf.add(2 * 10**8, yaw_pose(0.2, (2.0, 0.0, 0.0)))
    buf.add(0, yaw_pose(0.0))  # out of order: inserted
    mid, why = buf.pose_at(10**8)
    assert why == "" and np.allclose(mid, yaw_pose(0.1, (1.0, 0.0, 0.0)))
    assert "outside the odometry" in buf.pose_at(3 * 10**8)[1]
    buf.add(10**9, yaw_pose(0.2, (2.0, 0.0, 0.0)))
    assert "gap of 0.80 s" in buf.pose_at(5 * 10**8)[1]
    buf.add(12 * 10**8, yaw_pose(0.0))
    assert len(buf) == 3 and "outside" in buf.pose_at(10**8)[1]  # the oldest was dropped
    np.testing.assert_allclose(offset_matrix((1, 2, 3, 0, 0, np.pi / 2)), yaw_pose(np.pi / 2, (1, 2, 3)), atol=1e-12)
