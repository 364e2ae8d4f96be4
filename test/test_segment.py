"""Hit-voxel segmenter: the loss reads only scored hit voxels, `label_hits` labels exactly the hits with a non-empty
class, training through `olsd train segment` exports a model that loads (as does the same network saved as an
`lmscnet` stage; a damaged one does not) and that `olsd segment eval` scores as the trainer did, per class too,
and a short run learns toy scenes whose hit classes are decided by height."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch
import torch.nn.functional as F
import yaml

from olsd_ros.checkpoint import CheckpointError
from olsd_ros.cli.main import main
from olsd_ros.config import ConfigError
from olsd_ros.data import semantickitti as sk
from olsd_ros.errors import DataFormatError
from olsd_ros.grid.voxelize import occupancy
from olsd_ros.lmscnet.config import LMSCNetConfig
from olsd_ros.segment.model import Segmenter, hit_labels, hit_loss
from olsd_ros.segment.task import SegmentTask
from olsd_ros.spec import KITTI
from olsd_ros.taxonomy import IGNORE
from olsd_ros.train.config import load_config
from olsd_ros.train.trainer import Trainer

TINY = Path(__file__).resolve().parents[1] / "olsd_ros" / "configs" / "segment_tiny.yaml"
GROUND_Z, CELL = 9, 8
ROAD, CAR, BUILDING = 40, 10, 50  # raw ids; learning ids 9, 1, 13


def height_scene(rng: np.random.Generator) -> np.ndarray:
    """uint16 raw ids [256, 256, 32]: road at z 9 everywhere, and per 8x8 cell nothing, a car with its top at z
    10..12 or a building with its top at z 14..20, so the class of a column's top voxel is decided by its height."""
    grid = np.zeros(KITTI.grid, dtype=np.uint16)
    grid[:, :, GROUND_Z] = ROAD
    kinds = rng.integers(0, 3, (KITTI.grid[0] // CELL, KITTI.grid[1] // CELL))
    for (i, j), kind in np.ndenumerate(kinds):
        if kind:
            top = GROUND_Z + int(rng.integers(1, 4) if kind == 1 else rng.integers(5, 12))
            cells = (slice(i * CELL, (i + 1) * CELL), slice(j * CELL, (j + 1) * CELL), slice(GROUND_Z + 1, top + 1))
            grid[cells] = CAR if kind == 1 else BUILDING
    return grid


def top_surface_scan(grid: np.ndarray) -> np.ndarray:
    """float32 [N, 4]: points at the centres of the topmost occupied voxel of each column."""
    occupied = grid > 0
    top = grid.shape[2] - 1 - np.argmax(occupied[:, :, ::-1], axis=2)
    x, y = np.nonzero(occupied.any(axis=2))
    idx = np.c_[x, y, top[x, y]]
    return np.c_[KITTI.voxel_centers(idx), np.zeros(len(idx), dtype=np.float32)]


@pytest.fixture(scope="module")
def data_root(tmp_path_factory) -> Path:
    """SemanticKITTI-layout sequences 00 (3 frames) and 01 (1 frame) of height scenes: velodyne/ and voxels/."""
    root = tmp_path_factory.mktemp("segment_data")
    rng = np.random.default_rng(0)
    for seq, frames in (("00", 3), ("01", 1)):
        for f in range(frames):
            grid, seq_dir = height_scene(rng), root / "sequences" / seq
            sk.write_scan(seq_dir / "velodyne" / f"{f:06d}.bin", top_surface_scan(grid))
            sk.write_voxel_labels(seq_dir / "voxels" / f"{f:06d}.label", grid)
    return root


def tiny_config(data_root: Path, tmp_path: Path, model: dict | None = None, train: dict | None = None) -> Path:
    cfg = yaml.safe_load(TINY.read_text())
    cfg["data"]["root"], cfg["out"] = str(data_root), str(tmp_path / "run")
    cfg["model"].update(model or {})
    cfg["train"].update(train or {})
    path = tmp_path / "segment.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def val_scan(data_root: Path) -> tuple[np.ndarray, np.ndarray]:
    """occupancy bool [X, Y, Z] of sequence 01's scan and its learning-id voxel labels uint8 [X, Y, Z]."""
    seq = data_root / "sequences" / "01"
    occ = occupancy(sk.read_scan(seq / "velodyne" / "000000.bin")[:, :3], KITTI)
    return occ, KITTI.taxonomy.to_learning(sk.read_voxel_labels(seq / "voxels" / "000000.label", KITTI.grid))


def test_loss_reads_only_scored_hit_voxels_and_classes_1_up():
    g = torch.Generator().manual_seed(0)
    logits = torch.randn(2, 5, 6, 6, 3, generator=g, requires_grad=True)
    occ = torch.rand(2, 6, 6, 3, generator=g) < 0.4
    target = torch.randint(0, 5, (2, 6, 6, 3), generator=g).to(torch.uint8)
    target[0, :2] = IGNORE
    weights = torch.tensor([9.0, 1.0, 2.0, 0.5, 3.0])
    loss = hit_loss(logits, occ, target, weights)
    scored = occ & (target != 0) & (target != IGNORE)
    flat, t = logits.movedim(1, -1)[scored][:, 1:], target[scored].long() - 1
    assert torch.allclose(loss, F.cross_entropy(flat, t, weight=weights[1:]))
    assert torch.allclose(hit_loss(logits, occ, target), F.cross_entropy(flat, t))

    off_hits = torch.where(occ, target, torch.randint(0, 5, target.shape, generator=g).to(torch.uint8))
    assert not torch.equal(off_hits, target) and torch.equal(hit_loss(logits, occ, off_hits, weights), loss)
    no_empty = logits.detach().clone()
    no_empty[:, 0] = 100 * torch.randn(2, 6, 6, 3, generator=g)  # the empty class's logit is not read
    assert torch.allclose(hit_loss(no_empty, occ, target, weights), loss)
    i = tuple(torch.nonzero(scored)[0])
    for value in (target[i] % 4 + 1, 0, IGNORE):  # another class, empty, ignored: all change the loss
        at_hit = target.clone()
        at_hit[i] = value
        assert not torch.allclose(hit_loss(logits, occ, at_hit, weights), loss)

    none = hit_loss(logits, torch.zeros_like(occ), target, weights)
    none.backward()
    assert none.item() == 0.0 and torch.isfinite(logits.grad).all()


def test_label_hits_labels_exactly_the_hits_with_a_class():
    torch.manual_seed(0)
    config = LMSCNetConfig(grid=KITTI.grid, num_classes=KITTI.num_classes, channels=(4, 8), groups=4,
                           head_channels=2, head_dilations=(1,))
    net = config.build()
    with torch.no_grad():
        net.head.classifier.bias[0] = 1e6  # the empty class wins everywhere unless it is left out
    segmenter = Segmenter(net, config, "kitti")
    occ = np.random.default_rng(0).random(KITTI.grid) < 0.02
    labels = segmenter.label_hits(occ)
    assert labels.shape == KITTI.grid and labels.dtype == np.uint8
    assert (labels[~occ] == 0).all() and (labels[occ] >= 1).all() and (labels[occ] < KITTI.num_classes).all()
    assert len(np.unique(labels[occ])) > 1  # per-voxel argmax, not a constant
    t = torch.from_numpy(occ)[None]
    with torch.no_grad():  # the hits-only classifier gives the dense network's labels
        np.testing.assert_array_equal(labels, hit_labels(net(t), t)[0].numpy())
    np.testing.assert_array_equal(segmenter.label_and_complete(occ)[0], labels)
    with torch.no_grad():
        net.head.classifier.bias[0] = 0.0  # now the empty class competes: the dense completion
        hits, completion = segmenter.label_and_complete(occ)
        np.testing.assert_array_equal(completion, net(t).argmax(1)[0].numpy())  # the network's own completion
    np.testing.assert_array_equal(hits, segmenter.label_hits(occ))
    assert len(np.unique(completion)) > 2
    assert segmenter.num_classes == KITTI.num_classes and segmenter.spec == "kitti"
    with pytest.raises(DataFormatError, match=r"expected the kitti grid \(256, 256, 32\)"):
        segmenter.label_hits(occ[:128])


def test_config_errors(data_root, tmp_path):
    with pytest.raises(ConfigError, match=r"\['num_classes'\] come from the kitti spec"):
        SegmentTask(load_config(tiny_config(data_root, tmp_path, model={"num_classes": 5})))
    with pytest.raises(ConfigError, match="head_chanels"):
        SegmentTask(load_config(tiny_config(data_root, tmp_path, model={"head_chanels": 2})))


def test_train_through_the_cli_exports_a_model_that_loads(data_root, tmp_path, capsys):
    torch.set_num_threads(1)
    assert main(["train", "segment", "--config", str(tiny_config(data_root, tmp_path)), "--no-progress"]) == 0
    records = [json.loads(line) for line in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    evals = [r for r in records if "val/hit_accuracy" in r]
    assert [r["step"] for r in evals] == [2, 4]
    model_dir = tmp_path / "run" / "model"
    meta = yaml.safe_load((model_dir / "config.yaml").read_text())
    assert meta["stage"] == "segment" and meta["spec"] == "kitti" and meta["provenance"]["steps"] == 4
    weights = meta["model"]["class_weights"]
    assert weights[9] < 1.0 and weights[1] < 1.0 and weights[13] < 1.0 and weights[2] == 1.0  # hit counts only

    segmenter = Segmenter.from_pretrained(model_dir, spec="kitti")
    occ, target = val_scan(data_root)
    labels = segmenter.label_hits(occ)
    assert (labels[~occ] == 0).all() and (labels[occ] >= 1).all()
    # the last validation (the one val frame) is the exported model's hit accuracy and mIoU, recomputed by hand
    scored = occ & (target != 0) & (target != IGNORE)
    got, want = labels[scored], target[scored]
    present = np.unique(want)
    miou = np.mean([((got == c) & (want == c)).sum() / ((got == c) | (want == c)).sum() for c in present])
    assert evals[-1]["val/hit_accuracy"] == pytest.approx(float((got == want).mean()), abs=1e-6)
    assert evals[-1]["val/hit_miou"] == pytest.approx(float(miou), abs=1e-6)
    capsys.readouterr()
    assert main(["segment", "eval", "--model", str(model_dir), "--data", str(data_root), "--sequences", "01"]) == 0
    scores = json.loads(capsys.readouterr().out)
    assert scores["frames"] == 1 and scores["hit_accuracy"] == pytest.approx(evals[-1]["val/hit_accuracy"], abs=1e-6)
    names = KITTI.taxonomy.class_names
    assert scores["hit_iou"] == pytest.approx(
        {names[c]: float(((got == c) & (want == c)).sum() / ((got == c) | (want == c)).sum()) for c in present})
    with pytest.raises(CheckpointError, match="made for the 'kitti' spec, expected 'indoor'"):
        Segmenter.from_pretrained(model_dir, spec="indoor")
    as_baseline = tmp_path / "as_lmscnet"  # the baseline's network (stage lmscnet) serves as a front end too
    shutil.copytree(model_dir, as_baseline)
    (as_baseline / "config.yaml").write_text(yaml.safe_dump({**meta, "stage": "lmscnet"}))
    np.testing.assert_array_equal(Segmenter.from_pretrained(as_baseline, spec="kitti").label_hits(occ), labels)
    for key, value, message in (("stage", "vae", "holds a 'vae' model, expected 'segment' or 'lmscnet'"),
                                ("model", {**meta["model"], "head_channels": 3}, "does not describe the weights")):
        damaged = tmp_path / f"damaged_{key}"
        shutil.copytree(model_dir, damaged)
        (damaged / "config.yaml").write_text(yaml.safe_dump({**meta, key: value}))
        with pytest.raises(CheckpointError, match=message):
            Segmenter.from_pretrained(damaged)


def test_short_run_learns_classes_decided_by_height(data_root, tmp_path):
    torch.set_num_threads(1)
    cfg = load_config(tiny_config(data_root, tmp_path, model={"head_channels": 4},
                                  train={"steps": 30, "lr": 0.02, "eval_every": 30, "ckpt_every": 30}))
    model_dir = Trainer(cfg, SegmentTask(cfg), progress=False).fit()
    last = json.loads((tmp_path / "run" / "metrics.jsonl").read_text().splitlines()[-1])
    assert last["step"] == 30 and last["val/hit_accuracy"] > 0.9 and last["val/hit_miou"] > 0.8  # chance: ~1/3
    occ, target = val_scan(data_root)
    labels = Segmenter.from_pretrained(model_dir).label_hits(occ)
    assert (labels[occ] == target[occ]).mean() > 0.9
