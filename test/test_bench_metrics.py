"""Generation metrics (MMD, KID, scene features) and the dense baseline's pieces (U-Net shapes, peak memory)."""

import numpy as np
import pytest
import torch

from olsd_ros.bench.dense import DenseLatentUNet, peak_rss_during
from olsd_ros.bench.generation import kid, mmd_rbf, scene_features, standardise
from olsd_ros.data.ssc_dataset import SemanticGridDataset
from olsd_ros.spec import KITTI
from olsd_ros.vae.pretrained import load_vae


def _gauss(seed: int, n: int = 60, d: int = 8, shift: float = 0.0) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=(n, d)) + shift


def test_mmd_is_near_zero_for_one_distribution_and_positive_for_shifted():
    same = mmd_rbf(_gauss(0), _gauss(1))
    shifted = mmd_rbf(_gauss(0), _gauss(1, shift=1.5))
    assert abs(same) < 0.03
    assert shifted > 0.2 and shifted > 10 * abs(same)


def test_mmd_is_symmetric():
    x, y = _gauss(0, n=30), _gauss(1, n=45, shift=0.5)
    assert mmd_rbf(x, y) == pytest.approx(mmd_rbf(y, x), rel=1e-12)


def test_kid_separates_distributions_and_has_a_spread():
    same_mean, same_std = kid(_gauss(0), _gauss(1), num_subsets=50, subset_size=40, seed=0)
    far_mean, far_std = kid(_gauss(0), _gauss(1, shift=1.5), num_subsets=50, subset_size=40, seed=0)
    assert abs(same_mean) < 0.2 < far_mean
    assert same_std >= 0 and far_std > 0


def test_kid_is_seeded_and_clips_the_subset_size():
    x, y = _gauss(0, n=10), _gauss(1, n=7)
    assert kid(x, y, 20, 1000, seed=3) == kid(x, y, 20, 1000, seed=3)
    assert kid(x, y, 5, 1000, seed=0) == kid(x, y, 5, 7, seed=0)  # subsets hold at most min(M, N) rows


def test_kid_of_two_sets_no_larger_than_a_subset_has_no_spread():
    x, y = _gauss(0, n=8), _gauss(1, n=8, shift=0.5)
    mean, std = kid(x, y, 20, 1000, seed=0)
    assert std is None and mean == pytest.approx(kid(x, y, 1, 8, seed=5)[0])  # every subset is the whole set
    assert kid(x, y, 20, 6, seed=0)[1] > 0  # smaller subsets differ


def test_standardise_uses_the_reference_statistics_with_a_floored_scale():
    ref = _gauss(0, shift=3.0)
    ref[:, 0] = 1.0  # a constant dimension is only centred
    ref[:, 1] = 0.5 + 1e-9 * ref[:, 2]  # a nearly constant one is scaled by min_std, not by ~1e-9
    z = standardise(ref, ref, min_std=0.01)
    assert np.allclose(z[:, 2:].mean(0), 0) and np.allclose(z[:, 2:].std(0), 1) and np.all(z[:, 0] == 0)
    shifted = standardise(ref[:1] + 0.1, ref, min_std=0.01)
    assert shifted[0, 1] == pytest.approx(10.0, rel=1e-3)


@pytest.fixture(scope="module")
def tiny(tiny_models):
    models = tiny_models
    grids = SemanticGridDataset(models.parent / "data", ["00"], KITTI, augment=False)
    return load_vae(models / "vae", "cpu", "kitti"), torch.stack([grids[i] for i in range(3)])


def test_scene_features_shape_determinism_and_batch_invariance(tiny):
    vae, grids = tiny
    f = scene_features(vae, grids, batch_size=2)
    assert f.shape == (3, 2 * vae.cfg.latent_dim + vae.cfg.num_classes) and f.dtype == np.float64
    assert np.array_equal(f, scene_features(vae, grids, batch_size=2))
    assert np.allclose(f, scene_features(vae, grids, batch_size=1), atol=1e-5)
    hist = f[:, 2 * vae.cfg.latent_dim:-1]
    assert np.allclose(hist.sum(1), 1.0) and np.all(f[:, -1] > 0)
    assert not np.allclose(f[0], f[1])  # different toy scenes, different features


def test_scene_features_of_an_empty_scene_are_finite(tiny):
    vae, grids = tiny
    f = scene_features(vae, torch.zeros_like(grids[:1]))
    assert np.all(np.isfinite(f)) and f[0, -1] == 0 and np.all(f[0, 2 * vae.cfg.latent_dim:] == 0)


def test_dense_unet_keeps_the_latent_shape_and_starts_at_zero():
    net = DenseLatentUNet(4, (8, 16), groups=4).eval()
    x = torch.randn(2, 4, 8, 8, 4)
    with torch.no_grad():
        y = net(x, torch.tensor([10, 900]))
    assert y.shape == x.shape and torch.all(y == 0)
    torch.nn.init.normal_(net.conv_out.weight)
    with torch.no_grad():
        assert net(x, torch.tensor([10, 900])).abs().sum() > 0


def test_peak_rss_during_sees_a_200_mb_allocation():
    def alloc() -> float:
        a = np.ones(200 * 2**20 // 8)
        return float(a[::4096].sum())

    total, mib = peak_rss_during(alloc)
    assert total == pytest.approx(200 * 2**20 / 8 / 4096)
    assert mib >= 150
    _, idle = peak_rss_during(lambda: None)
    assert idle < 50


def test_ground_coverage_and_class_share_distance_known_values():
    from olsd_ros.bench.generation import ground_coverage, readable_stats, upright_coverage

    a = np.zeros((1, 4, 4, 10), np.uint8)
    a[0, :2, :, 3] = 9          # half the columns have a floor at layer 3 (the lowest occupied)
    a[0, 3, 3, 8] = 1           # a voxel 1 m (5 layers of 0.2 m) above it: outside the lowest metre
    assert ground_coverage(a, 0.2) == pytest.approx(0.5)
    b = np.zeros_like(a)
    b[0, :, :, 0] = 9           # a full floor
    stats = readable_stats(a, b, 20, 0.2)
    assert stats["ground_coverage_reference"] == pytest.approx(1.0)
    assert stats["class_share_tv"] == pytest.approx(1 / 9)  # a: 8/9 road + 1/9 car, b: all road
    assert ground_coverage(np.zeros_like(a), 0.2) == 0.0
    assert upright_coverage(a, 0.2, above_m=1.0) == pytest.approx(1 / 16)  # the voxel 1 m up, in 1 of 16 columns
    assert upright_coverage(a, 0.2, above_m=1.2) == 0.0
    assert stats["upright_coverage"] == pytest.approx(0.0) and stats["upright_coverage_reference"] == 0.0
