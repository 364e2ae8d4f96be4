import numpy as np
import pytest

from olsd_ros.data import semantickitti as sk
from olsd_ros.errors import DataFormatError
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.spec import KITTI
from olsd_ros.taxonomy import IGNORE, SEMANTIC_KITTI


def iou(a: np.ndarray, b: np.ndarray) -> float:
    return float((a & b).sum() / (a | b).sum())


@pytest.mark.parametrize("frame", [0, 5])
def test_reproduces_official_voxels_v10(request, frame):
    kitti_seq = request.getfixturevalue("kitti_seq" if frame == 0 else "full_kitti_seq")  # frame 5: ../shared
    scan = sk.read_scan(kitti_seq / "velodyne" / f"{frame:06d}.bin")
    ref = sk.read_voxel_bits(kitti_seq / "voxels" / f"{frame:06d}.bin", KITTI.grid)
    assert iou(vz.occupancy(scan, KITTI, "1.0"), ref) >= 0.99
    assert iou(vz.occupancy(scan, KITTI, "1.1"), ref) < 0.5
    assert not vz.occupancy(scan, KITTI, "1.0")[:, :, 0].any()


def test_cli_voxelize_matches_official(tmp_path, kitti_seq):
    from olsd_ros.cli.main import main

    out = tmp_path / "000000.bin"
    rc = main(["voxelize", str(kitti_seq / "velodyne" / "000000.bin"), "--voxel-version", "1.0",
               "--labels", str(kitti_seq / "labels" / "000000.label"), "--out", str(out)])
    assert rc == 0
    ref = sk.read_voxel_bits(kitti_seq / "voxels" / "000000.bin", KITTI.grid)
    assert iou(sk.read_voxel_bits(out, KITTI.grid), ref) >= 0.99
    labels = sk.read_voxel_labels(out.with_suffix(".label"), KITTI.grid)
    assert {40, 50, 70} <= set(np.unique(labels).tolist())
    assert main(["voxelize", str(tmp_path / "nope.bin"), "--out", str(out)]) == 2


def test_majority_label_and_ignore():
    pts = np.array([[0.05, 0.05, -1.95]] * 3 + [[0.25, 0.05, -1.95]] * 2 + [[0.45, 0.05, -1.95]])
    lab = np.array([9, 9, 1, 0, 0, 1], dtype=np.uint8)
    grid = vz.semantic_grid(pts, lab, KITTI)
    assert grid[0, 128, 0] == 9 and grid[1, 128, 0] == IGNORE and grid[2, 128, 0] == 1
    assert (grid > 0).sum() == 3
    tie = vz.semantic_grid(pts[:2], np.array([13, 9]), KITTI)
    assert tie[0, 128, 0] == 9
    with pytest.raises(DataFormatError, match="one per point"):
        vz.semantic_grid(pts, lab[:2], KITTI)


def test_semantic_grid_real_scan(kitti_seq):
    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    learn = SEMANTIC_KITTI.to_learning(sk.read_point_labels(kitti_seq / "labels" / "000000.label"))
    grid = vz.semantic_grid(scan, learn, KITTI)
    assert ((grid > 0) == vz.occupancy(scan, KITTI)).all()
    counts = np.bincount(grid[(grid > 0) & (grid < IGNORE)], minlength=20)
    assert counts[[9, 13, 15]].min() > 500  # road, building, vegetation


def test_non_finite_and_out_of_range_points_dropped():
    pts = np.array([[np.nan, 0, 0], [np.inf, 1, 1], [100.0, 0, 0], [-1.0, 0, 0], [1.0, 0.0, 0.0]])
    occ = vz.occupancy(pts, KITTI)
    assert occ.sum() == 1 and occ[5, 128, 10]
    with pytest.raises(DataFormatError):
        vz.occupancy(np.zeros((4, 2)), KITTI)


def test_coarse_occupancy():
    occ = np.zeros(KITTI.grid, dtype=bool)
    occ[8, 15, 3] = True
    coarse = vz.coarse_occupancy(occ, KITTI)
    assert coarse.shape == (32, 32, 16) and coarse.sum() == 1 and coarse[1, 1, 1]


def test_ray_carving_single_ray():
    pts = np.array([[10.1, 0.1, 0.1]])  # straight ahead along +x from the sensor at (0, 0, 0)
    state = carving.tri_state(pts, KITTI)
    assert state[50, 128, 10] == carving.OCCUPIED
    assert (state[:50, 128, 10] == carving.FREE).all()
    assert (state[51:, 128, 10] == carving.UNKNOWN).all()
    assert (state == carving.FREE).sum() == 50 and (state == carving.OCCUPIED).sum() == 1
    coarse = carving.coarse_tri_state(state, KITTI)
    assert coarse[6, 16, 5] == carving.OCCUPIED and (coarse[:6, 16, 5] == carving.FREE).all()
    assert (coarse == carving.FREE).sum() == 6


def test_ray_carving_real_scan_consistent(kitti_seq):
    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    state = carving.tri_state(scan, KITTI)
    occ = vz.occupancy(scan, KITTI)
    assert ((state == carving.OCCUPIED) == occ).all()
    free = state == carving.FREE
    assert free.sum() > 5 * occ.sum()
    # the ground below the road is never seen through: free space stays above the lowest hits
    assert free[:, :, 0].sum() < 0.01 * free.sum()


def test_projective_carving_agrees_with_ray_traversal(kitti_seq):
    """The online fine carving (range-image test): hits exact, >= 95% of the voxels as the ray traversal, its free
    voxels almost all free for the traversal too (it is the more conservative: the ground between rings stays
    unknown), and a single ray carves only in front of its hit."""
    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    exact, fast = carving.tri_state(scan, KITTI), carving.fine_tri_state(scan, KITTI)
    assert np.array_equal(fast == carving.OCCUPIED, exact == carving.OCCUPIED)
    assert (fast == exact).mean() >= 0.95
    free = fast == carving.FREE
    assert free.sum() < (exact == carving.FREE).sum()
    assert free.sum() > 100_000 and (exact[free] == carving.FREE).mean() >= 0.9
    one = carving.fine_tri_state(np.array([[10.1, 0.1, 0.1]]), KITTI)
    carved = np.argwhere(one == carving.FREE)
    assert one[50, 128, 10] == carving.OCCUPIED and len(carved) >= 10  # voxels whose centre is in the ray's bin
    assert (carved[:, 0] < 50).all() and (np.abs(carved[:, 1:] - [128, 10]) <= 1).all()  # in front, on the ray


def test_grazing_margin_keeps_the_ground_a_low_ray_skims():
    """Flat ground 1.7 m below the sensor, scanned by rings at small depression: the voxel margin carves voxels
    the ground plane passes through (in front of far returns), the grazing margin none, and it carves a subset of
    the voxel margin's free space, the same above the horizon."""
    spec = KITTI
    az = np.radians(np.arange(-40.0, 40.0, 0.2))
    depression = np.radians(np.arange(2.0, 8.0, 0.4))
    d, a = np.meshgrid(depression, az, indexing="ij")
    reach = 1.7 / np.tan(d)
    ground = np.stack([reach * np.cos(a), reach * np.sin(a), np.full_like(a, -1.7)], -1).reshape(-1, 3)
    wall = np.stack([np.full(400, 30.0), np.linspace(-5, 5, 400), np.linspace(0.5, 3.5, 400)], 1)
    pts = np.concatenate([ground, wall]).astype(np.float32)
    voxel = carving.fine_tri_state(pts, spec) == carving.FREE
    grazing = carving.fine_tri_state(pts, spec, margin="grazing") == carving.FREE
    z = spec.lower[2] + (np.arange(spec.grid[2]) + 0.5) * spec.voxel_size
    holds_ground = np.abs(z + 1.7) < spec.voxel_size / 2  # the z layer the plane passes through
    assert voxel[:, :, holds_ground].sum() > 100 and grazing[:, :, holds_ground].sum() == 0
    assert not (grazing & ~voxel).any() and grazing.sum() > 1000
    above = z > 0.1
    np.testing.assert_array_equal(grazing[:, :, above], voxel[:, :, above])
    with pytest.raises(ValueError, match="carving margin 'wide'"):
        carving.fine_tri_state(pts, spec, margin="wide")


def test_coarse_carving_of_a_scan_matches_the_fine_carving(kitti_seq):
    """The online coarse carving: the same OCCUPIED cells, >= 99% of all cells as carving at the fine level."""
    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    fine = carving.coarse_tri_state(carving.tri_state(scan, KITTI), KITTI)
    fast = carving.coarse_tri_state_of_scan(scan, KITTI)
    assert fast.shape == KITTI.coarse and ((fast == carving.OCCUPIED) == (fine == carving.OCCUPIED)).all()
    assert (fast == fine).mean() >= 0.99 and (fast == carving.FREE).sum() > 1000
    single = carving.coarse_tri_state_of_scan(np.array([[10.1, 0.1, 0.1]]), KITTI)
    assert single[6, 16, 5] == carving.OCCUPIED and (single[:6, 16, 5] == carving.FREE).all()
    assert (single == carving.FREE).sum() == 6


def test_block_reductions_match_a_dense_reshape():
    from olsd_ros.grid.voxelize import block_any, block_count, block_max

    rng = np.random.default_rng(4)
    for factor in ((8, 8, 2), (2, 2, 1), (4, 2, 8)):
        grid = rng.integers(0, 3, size=(32, 16, 16)).astype(np.uint8)
        blocks = grid.reshape(32 // factor[0], factor[0], 16 // factor[1], factor[1], 16 // factor[2], factor[2])
        np.testing.assert_array_equal(block_max(grid, factor), blocks.max(axis=(1, 3, 5)))
        np.testing.assert_array_equal(block_any(grid == 2, factor), (blocks == 2).any(axis=(1, 3, 5)))
        np.testing.assert_array_equal(block_count(grid == 1, factor), (blocks == 1).sum(axis=(1, 3, 5)))


def test_fine_tri_states_of_one_range_image_equal_separate_carvings():
    spec = KITTI
    rng = np.random.default_rng(5)
    pts = rng.uniform([1, -20, -1.8], [45, 20, 2], size=(3000, 3))
    both = carving.fine_tri_states(pts, spec, 80.0, (1, 0))
    for reach, state in zip((1, 0), both, strict=True):
        np.testing.assert_array_equal(state, carving.fine_tri_state(pts, spec, 80.0, reach))
    assert (both[0] == carving.FREE).sum() < (both[1] == carving.FREE).sum()  # reach 1 carves less
    np.testing.assert_array_equal(carving.coarse_tri_state(both[1], spec),
                                  np.where(_block_any_of(both[1], carving.OCCUPIED), carving.OCCUPIED,
                                           np.where(_block_any_of(both[1], carving.FREE), carving.FREE,
                                                    carving.UNKNOWN)))


def _block_any_of(state: np.ndarray, value: int) -> np.ndarray:
    return (state == value).reshape(32, 8, 32, 8, 16, 2).any(axis=(1, 3, 5))
