"""LMSCNet baseline: shapes, the loss's ignore rule, scan/target pairs, training through `olsd train lmscnet`,
export, and `olsd eval --method lmscnet` on toy sequences whose scans see the top of every occupied column."""

import json
from pathlib import Path

import numpy as np
import pytest
import torch
import torch.nn.functional as F
import yaml
from rescoring import rescored
from toy_scenes import toy_grid

from olsd_ros.cli.main import main
from olsd_ros.config import ConfigError
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.sequence import write_sequence_meta
from olsd_ros.eval.predictors import LMSCNetPredictor
from olsd_ros.grid.voxelize import occupancy
from olsd_ros.lmscnet import LMSCNet, predict_labels, ssc_loss
from olsd_ros.lmscnet import model as lmscnet_model
from olsd_ros.lmscnet.dataset import ScanCompletionDataset
from olsd_ros.lmscnet.task import LMSCNetTask
from olsd_ros.spec import KITTI
from olsd_ros.taxonomy import IGNORE
from olsd_ros.train.config import load_config

TINY = Path(__file__).resolve().parents[1] / "olsd_ros" / "configs" / "lmscnet_tiny.yaml"
INVALID_X = 4  # voxels with x < 4 are marked .invalid


def top_surface_scan(grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """float32 [N, 4] points at the centres of the topmost occupied voxel of each column, raw labels uint32 [N]."""
    occupied = grid > 0
    top = grid.shape[2] - 1 - np.argmax(occupied[:, :, ::-1], axis=2)
    x, y = np.nonzero(occupied.any(axis=2))
    idx = np.c_[x, y, top[x, y]]
    points = np.c_[KITTI.voxel_centers(idx), np.zeros(len(idx), dtype=np.float32)]
    return points, grid[x, y, top[x, y]].astype(np.uint32)


def write_sequence(root: Path, frames: int, rng: np.random.Generator) -> Path:
    """A SemanticKITTI sequence of toy scenes: scans, point labels, voxels/*.label and .invalid, poses."""
    for f in range(frames):
        grid = toy_grid(rng)
        points, labels = top_surface_scan(grid)
        sk.write_scan(root / "velodyne" / f"{f:06d}.bin", points)
        sk.write_point_labels(root / "labels" / f"{f:06d}.label", labels)
        sk.write_voxel_labels(root / "voxels" / f"{f:06d}.label", grid)
        invalid = np.zeros(KITTI.grid, dtype=bool)
        invalid[:INVALID_X] = True
        sk.write_voxel_bits(root / "voxels" / f"{f:06d}.invalid", invalid)
    write_sequence_meta(root, np.tile(np.eye(4), (frames, 1, 1)), np.arange(frames) * 0.1, sk.NOMINAL_TR_VELO_TO_CAM)
    return root


@pytest.fixture(scope="module")
def data_root(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("lmscnet_data")
    rng = np.random.default_rng(0)
    for seq, frames in (("00", 3), ("01", 2)):
        write_sequence(root / "sequences" / seq, frames, rng)
    return root


def tiny_config(data_root: Path, tmp_path: Path, **model) -> Path:
    cfg = yaml.safe_load(TINY.read_text())
    cfg["data"]["root"], cfg["out"] = str(data_root), str(tmp_path / "run")
    cfg["model"].update(model)
    path = tmp_path / "lmscnet.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_network_shapes_and_shape_errors():
    torch.manual_seed(0)
    net = LMSCNet(height=8, num_classes=5, channels=(4, 8, 8), groups=2, head_channels=3, head_dilations=(1, 2))
    occ = torch.rand(2, 16, 24, 8) < 0.2
    logits = net(occ)
    assert logits.shape == (2, 5, 16, 24, 8)
    assert logits.movedim(1, -1).is_contiguous()  # channels-last storage: the loss and argmax need no copy
    moved = occ.clone()
    moved[0, 3, 3, 5] = ~moved[0, 3, 3, 5]
    assert not torch.allclose(net(moved)[0], logits[0]) and torch.allclose(net(moved)[1], logits[1])
    labels = predict_labels(logits)
    assert labels.dtype == torch.uint8 and torch.equal(labels.long(), logits.argmax(1))
    with pytest.raises(ValueError, match="divisible by 4"):
        net(torch.zeros(1, 18, 24, 8))
    with pytest.raises(ValueError, match=r"\[B, X, Y, 8\]"):
        net(torch.zeros(1, 16, 24, 6))


@pytest.mark.parametrize("dilations", [(), (1,), (1, 2), (2,)])
def test_voxel_logits_equal_the_dense_logits_at_the_voxels(dilations):
    """The sparse path (last residual conv at the requested voxels only) gives forward's logits there, at the
    grid's borders too (zero padding) and for every batch element, in row-major order."""
    torch.manual_seed(1)
    net = LMSCNet(height=8, num_classes=5, channels=(4, 8), groups=2, head_channels=3, head_dilations=dilations)
    with torch.no_grad():
        for p in net.parameters():
            p.add_(0.1 * torch.randn_like(p))  # biases and norms away from their init: every term matters
    occ = torch.rand(2, 16, 12, 8) < 0.3
    voxels = torch.rand(2, 16, 12, 8) < 0.2
    voxels[1, 0, 0, 0] = voxels[1, -1, -1, -1] = True
    with torch.no_grad():
        dense = net(occ).movedim(1, -1)[voxels]
        sparse = net.voxel_logits(occ, voxels)
    assert sparse.shape == (int(voxels.sum()), 5)
    torch.testing.assert_close(sparse, dense, atol=1e-5, rtol=1e-5)


def test_dense_labels_in_slabs_are_the_argmax_of_forward(monkeypatch):
    """LMSCNet.labels (the classifier a few x-slices at a time, the last slab partial) is forward's argmax."""
    torch.manual_seed(3)
    net = LMSCNet(height=8, num_classes=5, channels=(4, 8), groups=2, head_channels=3, head_dilations=(1,))
    occ = torch.rand(2, 16, 12, 8) < 0.3
    monkeypatch.setattr(lmscnet_model, "LABEL_SLAB", 3)
    with torch.no_grad():
        labels = net.labels(occ)
        expected = predict_labels(net(occ))
    assert len(torch.unique(expected)) > 1
    assert labels.dtype == torch.uint8 and torch.equal(labels, expected)


def test_the_lift_is_the_1x1_conv_read_as_features_per_voxel():
    """The head's lift (one matrix product in (z, feature) order) equals its 1x1 conv's output channel f * Z + z at
    voxel z, feature f (the layout the shipped weights were trained in), and comes out channels-last."""
    torch.manual_seed(2)
    net = LMSCNet(height=6, num_classes=5, channels=(4, 8), groups=2, head_channels=3, head_dilations=(1,))
    bev = torch.randn(2, 4, 8, 10)
    with torch.no_grad():
        lifted = net.head._lifted(bev)
        conv = net.head.lift(bev).view(2, 3, 6, 8, 10)  # [B, F, Z, X, Y]
    assert lifted.shape == (2, 3, 8, 10, 6)
    assert lifted.is_contiguous(memory_format=torch.channels_last_3d)
    torch.testing.assert_close(lifted, conv.permute(0, 1, 3, 4, 2), atol=1e-6, rtol=1e-5)


def test_loss_skips_ignored_voxels_and_weights_classes():
    g = torch.Generator().manual_seed(0)
    logits = torch.randn(2, 4, 6, 6, 3, generator=g)
    target = torch.randint(0, 4, (2, 6, 6, 3), generator=g).to(torch.uint8)
    target[0, :3] = IGNORE
    weights = torch.tensor([0.5, 1.0, 2.0, 4.0])
    loss = ssc_loss(logits, target, weights)
    scored = target != IGNORE
    flat, t = logits.movedim(1, -1)[scored], target[scored].long()
    manual = (weights[t] * -flat.log_softmax(-1).gather(1, t[:, None])[:, 0]).sum() / weights[t].sum()
    assert torch.allclose(loss, manual)
    changed = logits.clone()
    changed[0, :, :3] = 100 * torch.randn(4, 3, 6, 3, generator=g)  # only ignored voxels change
    assert torch.allclose(ssc_loss(changed, target, weights), loss)
    assert not torch.allclose(ssc_loss(logits, target), loss)  # the weights matter
    assert torch.allclose(ssc_loss(logits, target), F.cross_entropy(flat, t))


def test_a_crop_without_scored_voxels_gives_a_zero_loss_and_gradient():
    logits = torch.randn(1, 4, 6, 6, 3, requires_grad=True)
    target = torch.full((1, 6, 6, 3), IGNORE, dtype=torch.uint8)
    loss = ssc_loss(logits, target, torch.ones(4))
    loss.backward()
    assert loss.item() == 0.0
    assert logits.grad is not None and not logits.grad.any()


def test_dataset_pairs_scan_occupancy_with_scored_targets(data_root):
    plain = ScanCompletionDataset(data_root, ["00"], KITTI, augment=False)
    occ, target = plain[1]
    seq = data_root / "sequences" / "00"
    points = sk.read_scan(seq / "velodyne" / "000001.bin")
    assert torch.equal(occ, torch.from_numpy(occupancy(points[:, :3], KITTI)))
    assert (target[:INVALID_X] == IGNORE).all()
    raw = sk.read_voxel_labels(seq / "voxels" / "000001.label", KITTI.grid)[INVALID_X:]
    assert np.array_equal(target[INVALID_X:].numpy(), KITTI.taxonomy.to_learning(raw))
    assert occ.sum() < (target[INVALID_X:] > 0).sum()  # the scan sees only the tops: there is something to complete
    flipped = ScanCompletionDataset(data_root, ["00"], KITTI, augment=True, seed=0)
    mirrored = [v for v in range(1, 40, 3) if not torch.equal(flipped[v][0], plain[v % 3][0])]
    assert mirrored and len(mirrored) < 13
    for v in mirrored[:2]:
        f_occ, f_target = flipped[v]
        p_occ, p_target = plain[v % 3]
        assert torch.equal(f_occ, p_occ.flip(1)) and torch.equal(f_target, p_target.flip(1))
    cropped = ScanCompletionDataset(data_root, ["00"], KITTI, augment=False, crop=(248, 256))
    offsets = set()
    for v in range(6):
        c_occ, c_target = cropped[v]
        p_occ, p_target = plain[v % 3]
        assert c_occ.shape == c_target.shape == (248, 256, 32)
        offsets |= {x0 for x0 in range(9) if torch.equal(c_occ, p_occ[x0:x0 + 248])
                    and torch.equal(c_target, p_target[x0:x0 + 248])}
    assert len(offsets) > 1  # every crop is a window of its scene, at seeded random offsets


def test_config_errors(data_root, tmp_path):
    with pytest.raises(ConfigError, match="head_chanels"):
        LMSCNetTask(load_config(tiny_config(data_root, tmp_path, head_chanels=2)))
    with pytest.raises(ConfigError, match=r"\['grid'\] come from the kitti spec"):
        LMSCNetTask(load_config(tiny_config(data_root, tmp_path, grid=[64, 64, 32])))
    with pytest.raises(ConfigError, match="multiples of 2 voxels"):
        LMSCNetTask(load_config(tiny_config(data_root, tmp_path), {"data": {"root": str(data_root), "crop": [63, 64],
                                                                            "train_sequences": ["00"],
                                                                            "val_sequences": ["01"]}}))
    with pytest.raises(ConfigError, match="divisible by 512"):
        LMSCNetTask(load_config(tiny_config(data_root, tmp_path, channels=[4] * 10)))


def test_train_export_and_eval_through_the_cli(data_root, tmp_path, capsys):
    torch.set_num_threads(1)
    config = tiny_config(data_root, tmp_path)
    cfg = yaml.safe_load(config.read_text())
    cfg["train"]["eval_batches"] = 2  # both frames of sequence 01: the last evaluation scores what `olsd eval` does
    config.write_text(yaml.safe_dump(cfg))
    assert main(["train", "lmscnet", "--config", str(config), "--no-progress"]) == 0
    records = [json.loads(line) for line in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    evals = [r for r in records if "val/miou" in r]
    assert [r["step"] for r in evals] == [2, 4]
    model_dir = tmp_path / "run" / "model"
    meta = yaml.safe_load((model_dir / "config.yaml").read_text())
    assert meta["stage"] == "lmscnet" and meta["spec"] == "kitti" and meta["provenance"]["steps"] == 4
    assert meta["model"]["grid"] == [256, 256, 32] and len(meta["model"]["class_weights"]) == 20
    assert main(["train", "lmscnet", "--config", str(config), "--no-progress", "--seed", "7",
                 "--out", str(tmp_path / "run7")]) == 0  # the overrides reach the run and its provenance
    assert yaml.safe_load((tmp_path / "run7" / "model" / "config.yaml").read_text())["provenance"]["seed"] == 7
    assert meta["provenance"]["seed"] != 7

    predictor = LMSCNetPredictor.from_pretrained(model_dir)
    points = sk.read_scan(data_root / "sequences" / "01" / "velodyne" / "000000.bin")
    pred = predictor.predict(points[:, :3])
    assert pred.grid.shape == KITTI.grid and pred.grid.dtype == np.uint8 and pred.grid.max() < 20
    assert {"voxelize", "network", "total"} <= set(pred.timings_ms)

    seq, out = data_root / "sequences" / "01", tmp_path / "eval"
    argv = ["eval", str(seq), "--method", "lmscnet", "--model", str(model_dir), "--out", str(out), "--quiet",
            "--png-every", "0"]
    assert main(argv) == 0
    summary = json.loads((out / "report.json").read_text())["summary"]
    assert summary["scored"] == 2 and summary["failed"] == 0
    _, iou, miou = rescored(out, seq, [f["frame"] for f in json.loads((out / "report.json").read_text())["frames"]])
    assert summary["iou"] == pytest.approx(iou, abs=1e-9) and summary["miou"] == pytest.approx(miou, abs=1e-9)
    # the exported weights are the evaluated ones: training's last validation = `olsd eval` of the same frames
    assert evals[-1]["val/iou_completion"] == pytest.approx(iou, abs=1e-6)
    assert evals[-1]["val/miou"] == pytest.approx(miou, abs=1e-6)
    assert summary["setting"]["method"] == "lmscnet" and summary["setting"]["model"] == str(model_dir.resolve())
    assert "network" in summary["stages_ms"]

    capsys.readouterr()
    missing = tmp_path / "no_such_model"
    assert main([*argv[:5], str(missing), "--out", str(tmp_path / "eval2")]) == 2
    assert f"{missing}: no such lmscnet model directory" in capsys.readouterr().err
