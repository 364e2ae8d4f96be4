"""Structure diffusion: U-Net, scan masks, training through the shared Trainer, reload, generate, complete."""

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from olsd_ros.config import ConfigError
from olsd_ros.data.semantickitti import write_voxel_labels
from olsd_ros.diffusion import RePaint
from olsd_ros.grid.voxelize import coarse_occupancy
from olsd_ros.spec import KITTI
from olsd_ros.structure import StructureModel, StructureUNet, scan_condition
from olsd_ros.structure.dataset import split_signal
from olsd_ros.structure.task import StructureTask
from olsd_ros.train.config import load_config
from olsd_ros.train.trainer import Trainer

TINY = Path(__file__).resolve().parents[1] / "olsd_ros" / "configs" / "structure_tiny.yaml"
ROAD, BUILDING = 40, 50  # raw SemanticKITTI ids


def synthetic_frame(seed: int) -> np.ndarray:
    """uint16 raw ids [256, 256, 32]: a road plane at z = 1 and a few random buildings."""
    rng = np.random.default_rng(seed)
    grid = np.zeros(KITTI.grid, dtype=np.uint16)
    grid[:, :, 1] = ROAD
    for _ in range(4):
        x, y = rng.integers(0, 220, size=2)
        w, d, h = rng.integers(8, 36, size=3)
        grid[x:x + w, y:y + d, 2:2 + min(h, 28)] = BUILDING
    return grid


@pytest.fixture(scope="module")
def dataset_root(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("structure_data")
    for seq, frames in (("00", 3), ("01", 1)):
        for i in range(frames):
            path = root / "sequences" / seq / "voxels" / f"{i:06d}.label"
            write_voxel_labels(path, synthetic_frame(10 * int(seq) + i))
    return root


def scan_points() -> np.ndarray:
    """float32 [N, 3]: hits on the ground (z = -1.73 m) and on a wall at x = 30 m, |y| <= 5 m."""
    rng = np.random.default_rng(0)
    ground = np.c_[rng.uniform(2, 40, 3000), rng.uniform(-15, 15, 3000), np.full(3000, -1.73)]
    wall = np.c_[np.full(1500, 30.05), rng.uniform(-5, 5, 1500), rng.uniform(-1.5, 2.0, 1500)]
    return np.concatenate([ground, wall]).astype(np.float32)


def coarse_cells(points: np.ndarray) -> set[tuple[int, int, int]]:
    """Coarse cells holding the points, computed by hand."""
    idx = np.floor((points - KITTI.lower) / KITTI.voxel_size).astype(int) // np.array(KITTI.coarse_factor)
    return set(map(tuple, idx.tolist()))


def test_unet_shape_and_timestep_dependence():
    unet = StructureUNet((4, 8, 8), groups=4)
    x = torch.randn(2, 1, 32, 32, 16, generator=torch.Generator().manual_seed(0))
    assert torch.equal(unet(x, torch.tensor([3, 900])), torch.zeros_like(x))  # zero-initialised output
    torch.nn.utils.vector_to_parameters(0.1 * torch.randn(sum(p.numel() for p in unet.parameters()),
                                                          generator=torch.Generator().manual_seed(1)),
                                        unet.parameters())
    a, b = unet(x, torch.tensor([3, 3])), unet(x, torch.tensor([900, 900]))
    assert a.shape == x.shape and not torch.allclose(a, b)
    with pytest.raises(ValueError, match="divisible by 4"):
        unet(torch.zeros(1, 1, 30, 32, 16), torch.tensor([1]))


def test_occupied_mask_marks_exactly_the_hit_cells():
    points = scan_points()
    x_ref, mask = scan_condition(points, KITTI, "occupied")
    assert x_ref.shape == mask.shape == (1, 1, 32, 32, 16)
    known = {tuple(c) for c in torch.nonzero(mask[0, 0]).tolist()}
    assert known == coarse_cells(points)
    assert torch.equal(x_ref, torch.where(mask > 0, 1.0, -1.0))


def test_tristate_mask_carves_free_cells_and_keeps_hits():
    points = scan_points()
    x_ref, mask = scan_condition(points, KITTI, "tristate")
    hits = coarse_cells(points)
    occupied = {tuple(c) for c in torch.nonzero((mask[0, 0] > 0) & (x_ref[0, 0] > 0)).tolist()}
    free = {tuple(c) for c in torch.nonzero((mask[0, 0] > 0) & (x_ref[0, 0] < 0)).tolist()}
    assert occupied == hits and not free & hits
    wall = points[points[:, 0] > 30]
    midways = coarse_cells(wall * 0.5) - hits  # halfway along the beams to the wall, no hit there
    assert midways and midways <= free
    behind_wall = coarse_cells(np.array([[45.0, 0.0, 1.0]], dtype=np.float32))
    assert not behind_wall & (free | occupied)  # no beam reached it: unknown


def test_split_signal_matches_coarse_occupancy(dataset_root):
    cfg = load_config(TINY, {"data": {"root": str(dataset_root), "train_sequences": ["00"], "val_sequences": ["01"]}})
    task = StructureTask(cfg)
    train, _ = task.datasets()
    labels = train[0].clone()
    labels[:8, :8, :] = 255  # ignore voxels do not count as occupied
    expected = coarse_occupancy(((labels != 0) & (labels != 255)).numpy(), KITTI)
    assert np.array_equal(split_signal(labels, KITTI).numpy(), expected)
    batch, cond = task.collate([labels, train[1]])
    assert batch.shape == (2, 1, 32, 32, 16) and set(batch.unique().tolist()) == {-1.0, 1.0} and cond is None


def test_scan_features_of_a_real_scan(kitti_seq):
    from olsd_ros.data.semantickitti import read_scan
    from olsd_ros.grid import carving
    from olsd_ros.grid.voxelize import occupancy
    from olsd_ros.structure.condition import FEATURES, scan_features

    points = read_scan(kitti_seq / "velodyne" / "000000.bin")[:, :3]
    f = scan_features(points, KITTI)
    assert f.shape == (len(FEATURES), 32, 32, 16) and f.dtype == np.float32
    hit, free, unknown, count, fill, low_fill, cmin, cmax, height = f
    assert np.array_equal(hit > 0, coarse_occupancy(occupancy(points, KITTI), KITTI))
    from olsd_ros.structure.condition import FEATURE_REACH

    fine = carving.fine_tri_state(points, KITTI, reach=FEATURE_REACH)
    assert np.array_equal(free > 0, carving.coarse_tri_state(fine, KITTI) == carving.FREE)
    assert np.all(hit + free + unknown == 1.0)
    assert np.array_equal(count > 0, hit > 0) and np.array_equal(fill > 0, hit > 0)
    assert np.all(low_fill <= 2 * fill + 1e-6)  # the lower half holds at most all the cell's hits
    seen = cmin >= 0
    assert seen.any() and np.all(cmin[seen] <= cmax[seen]) and np.all(cmax[~seen] == -1.0)
    assert np.all(seen[hit > 0])  # a column with a hit cell has a lowest hit
    assert np.allclose(height[0, 0], (np.arange(16) + 0.5) / 16)
    grazing = scan_features(points, KITTI, margin="grazing")
    fine = carving.fine_tri_state(points, KITTI, reach=FEATURE_REACH, margin="grazing")
    assert np.array_equal(grazing[1] > 0, carving.coarse_tri_state(fine, KITTI) == carving.FREE)
    assert 0 < grazing[1].sum() < free.sum() and np.array_equal(grazing[3:], f[3:])  # only the carving differs


def test_conditional_unet_drop_and_guidance():
    from olsd_ros.structure.model import as_model_fn

    torch.manual_seed(0)
    unet = StructureUNet((4, 8), 1, cond_channels=3, groups=4).eval()
    for p in unet.parameters():  # non-zero outputs so the comparisons below mean something
        torch.nn.init.normal_(p, std=0.1)
    x, t = torch.randn(2, 1, 8, 8, 4), torch.tensor([10, 10])
    cond = torch.randn(1, 3, 8, 8, 4)
    with torch.no_grad():
        assert torch.equal(unet(x, t), unet(x, t, torch.zeros(2, 3, 8, 8, 4)))  # None = the dropped condition
        conditional, uncond = as_model_fn(unet, cond)(x, 10), as_model_fn(unet)(x, 10)
        assert not torch.allclose(conditional, uncond)
        guided = as_model_fn(unet, cond, guidance=2.0)(x, 10)
        assert torch.allclose(guided, uncond + 2.0 * (conditional - uncond), atol=1e-5)
    with pytest.raises(ValueError, match="condition"):
        unet(x, t, torch.zeros(2, 2, 8, 8, 4))
    with pytest.raises(ValueError, match="without condition channels"):
        StructureUNet((4, 8), 1, groups=4)(x, t, cond.expand(2, -1, -1, -1, -1))


def test_bottleneck_attention_starts_as_identity_and_sees_the_whole_grid():
    from olsd_ros.structure.unet import SelfAttention3d

    torch.manual_seed(0)
    plain = StructureUNet((4, 8), 1, cond_channels=3, groups=4)
    for p in plain.parameters():
        torch.nn.init.normal_(p, std=0.1)
    grown = StructureUNet((4, 8), 1, cond_channels=3, groups=4, attention=True)
    missing, unexpected = grown.load_state_dict(plain.state_dict(), strict=False)
    assert sorted(missing) == sorted(grown.optional_keys) and missing and not unexpected
    x, t = torch.randn(2, 1, 8, 8, 4), torch.tensor([10, 500])
    with torch.no_grad():
        assert torch.allclose(grown(x, t), plain(x, t), atol=1e-6)  # zero output projection: unchanged at first
    attn = SelfAttention3d(8, heads=4, groups=4)
    for p in attn.parameters():
        torch.nn.init.normal_(p, std=0.3)
    h = torch.randn(1, 8, 4, 4, 2)
    far = h.clone()
    far[0, :, 3, 3, 1] += 5.0  # one cell in the far corner changes
    with torch.no_grad():
        assert not torch.allclose(attn(h)[0, :, 0, 0, 0], attn(far)[0, :, 0, 0, 0])  # cell (0, 0, 0) sees it
    with pytest.raises(ValueError, match="heads"):
        SelfAttention3d(6, heads=4)


def test_deeper_unet_starts_from_a_shallower_one_unchanged():
    torch.manual_seed(0)
    plain = StructureUNet((4, 8), 1, cond_channels=3, groups=4)
    for p in plain.parameters():
        torch.nn.init.normal_(p, std=0.1)
    deeper = StructureUNet((4, 8), 2, cond_channels=3, groups=4)
    missing, unexpected = deeper.load_state_dict(plain.state_dict(), strict=False)
    assert sorted(missing) == sorted(deeper.optional_keys) and not unexpected
    assert {k.split(".")[2] for k in deeper.optional_keys} == {"1"}  # only the second block of each level
    x, t, cond = torch.randn(2, 1, 8, 8, 4), torch.tensor([10, 500]), torch.randn(2, 3, 8, 8, 4)
    with torch.no_grad():
        assert torch.allclose(deeper(x, t, cond), plain(x, t, cond), atol=1e-6)
        for p in deeper.up_blocks[0][1].conv2.parameters():
            torch.nn.init.normal_(p, std=0.1)
        assert not torch.allclose(deeper(x, t, cond), plain(x, t, cond), atol=1e-3)  # the new block is live


def test_config_errors(dataset_root):
    with pytest.raises(ConfigError, match="chanels"):
        StructureTask(load_config(TINY, {"model": {"chanels": [4, 8]}}))
    with pytest.raises(ConfigError, match="divisible"):
        StructureTask(load_config(TINY, {"model": {"channels": [4, 8, 8, 8, 8, 8]}}))
    with pytest.raises(ConfigError, match="carving_margin 'wide'"):
        StructureTask(load_config(TINY, {"data": {"root": str(dataset_root), "carving_margin": "wide"}}))


def test_train_export_reload_generate_and_complete(dataset_root, tmp_path):
    data = {"root": str(dataset_root), "train_sequences": [0], "val_sequences": ["01"]}
    cfg = load_config(TINY, {"data": data, "out": str(tmp_path / "run")})
    model_dir = Trainer(cfg, StructureTask(cfg), progress=False).fit()
    records = [json.loads(line) for line in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    evals = [r for r in records if "val/occupancy_sample" in r]
    assert [r["step"] for r in evals] == [3, 6] and all(np.isfinite(r["val/mse_t100"]) for r in evals)
    assert 0 < evals[-1]["val/occupancy_val"] < 1

    model = StructureModel.from_pretrained(model_dir, "cpu", "kitti")
    assert model.config.channels == (4, 8) and model.config.beta_schedule == "cosine"
    grids = model.generate(2, steps=3, generator=torch.Generator().manual_seed(0))
    assert grids.shape == (2, 32, 32, 16) and grids.dtype == torch.bool
    assert torch.equal(grids, model.generate(2, steps=3, generator=torch.Generator().manual_seed(0)))

    points = scan_points()
    x_ref, mask = scan_condition(points, KITTI, "occupied")
    done = model.complete(x_ref, mask, steps=4, generator=torch.Generator().manual_seed(1), batch=2)
    assert done.shape == (2, 32, 32, 16)
    assert done[:, mask[0, 0] > 0].all()  # every observed-occupied cell is occupied: 100 %

    x_ref, mask = scan_condition(points, KITTI, "tristate")
    done = model.complete(x_ref, mask, steps=4, repaint=RePaint(2, 2), generator=torch.Generator().manual_seed(2))
    known = mask[0, 0] > 0
    assert torch.equal(done[0][known], x_ref[0, 0][known] > 0)  # hits stay occupied, carved cells stay free
    assert (~done[0][known & (x_ref[0, 0] < 0)]).all()


def test_conditional_evaluation_scores_the_dropped_condition_too(tmp_path):
    from toy_scenes import write_toy_sequences

    cond_cfg = TINY.with_name("structure_tiny_cond.yaml")
    root = write_toy_sequences(tmp_path, {"00": 2, "01": 2}, scans=True)
    data = {"root": str(root), "train_sequences": ["00"], "val_sequences": ["01"]}
    task = StructureTask(load_config(cond_cfg, {"data": data}))
    torch.manual_seed(0)
    model = task.build_model()
    torch.nn.init.normal_(model.conv_out.weight, std=0.1)  # zero at init: the output would not see the condition
    val = task.datasets()[1]
    with torch.no_grad():  # as the trainer calls it
        metrics = task.evaluate(model, iter([task.collate([val[0], val[1]])]), torch.device("cpu"))
    steps = [int(t) for t in task.eval_cfg["timesteps"]]
    assert {f"mse_uncond_t{t}" for t in steps} | {"coarse_iou_1step"} <= set(metrics)
    assert any(metrics[f"mse_uncond_t{t}"] != metrics[f"mse_t{t}"] for t in steps)  # the condition was dropped


def test_structure_eval_scores_hit_cells_and_models(tiny_models):
    from olsd_ros.grid import carving
    from olsd_ros.structure.evaluate import coarse_iou, held_out_frames

    frames = held_out_frames(tiny_models.parent / "data", ["01"], KITTI)
    assert len(frames) == 2
    truth, state, _ = frames[0]
    hits = torch.from_numpy(state == carving.OCCUPIED)
    expected = sum(int((torch.from_numpy(s == carving.OCCUPIED) & t).sum()) for t, s, _ in frames) / sum(
        int((torch.from_numpy(s == carving.OCCUPIED) | t).sum()) for t, s, _ in frames)
    assert hits.any() and coarse_iou(None, frames, "", 0)[0] == pytest.approx(expected)
    model = StructureModel.from_pretrained(tiny_models / "structure")
    a, b = coarse_iou(model, frames, "learned", 2), coarse_iou(model, frames, "learned", 2)
    assert a[0] == b[0] and 0.0 < a[0] <= 1.0  # seeded
    assert coarse_iou(model, frames, "both", 2)[0] != coarse_iou(model, frames, "blend", 2)[0]
