import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import yaml
from toy_scenes import toy_grid, write_toy_sequences

from olsd_ros.checkpoint import CheckpointError
from olsd_ros.cli.main import main
from olsd_ros.nn import extract_patches
from olsd_ros.spec import KITTI
from olsd_ros.vae.model import GraphVAE, VAEConfig
from olsd_ros.vae.pretrained import load_vae

CONFIGS = Path(__file__).resolve().parents[1] / "olsd_ros" / "configs"
TINY_CFG = yaml.safe_load((CONFIGS / "vae_tiny.yaml").read_text())
TINY = {k: v for k, v in TINY_CFG["model"].items() if k != "depth_stop"}


def grid_batch(seed: int, n: int = 1) -> torch.Tensor:
    import numpy as np

    rng = np.random.default_rng(seed)
    return torch.stack([torch.from_numpy(KITTI.taxonomy.to_learning(toy_grid(rng))) for _ in range(n)])


@pytest.mark.parametrize("depth_stop", [5, 6])
def test_shapes_and_structure(depth_stop):
    torch.manual_seed(0)
    model = GraphVAE(VAEConfig(20, (4, 4, 1), depth_stop=depth_stop, **{**TINY, "channels": (8, 16)}))
    grid = grid_batch(1, 2)
    posterior, decoded = model(grid)
    graphs = decoded.graphs
    assert posterior.mean.shape == (graphs.graphs[depth_stop].num_nodes, 4)
    # teacher-forced decoding uses exactly the true non-empty patches
    _, coords, nonempty = extract_patches(grid, (4, 4, 1))
    assert decoded.patch_nodes.numel() == int(nonempty.sum())
    assert decoded.voxel_logits.shape == (coords.shape[0], 20, 4, 4, 1)
    assert set(decoded.split_logits) == set(range(depth_stop, 7))
    split = sum(s.mean() for s in decoded.split_logits.values())
    loss = decoded.voxel_logits.logsumexp(1).mean() + posterior.kl() + split
    loss.backward()
    assert all(p.grad is not None and torch.isfinite(p.grad).all() for p in model.parameters() if p.requires_grad)
    with torch.no_grad():
        free = model.decode(posterior.mean, graphs, known_depth=5)
    assert free.graphs.octree.num_nodes(6) == graphs.octree.num_nodes(6)  # same candidates from depth-5 splits
    out = model.to_grid(free, tuple(grid.shape))
    assert out.shape == grid.shape and out.dtype == torch.uint8


def write_config(tmp_path: Path, data: Path, steps: int, depth_stop: int = 5) -> Path:
    cfg = {**TINY_CFG, "out": str(tmp_path / "run"), "data": {**TINY_CFG["data"], "root": str(data)},
           "model": {**TINY_CFG["model"], "depth_stop": depth_stop},
           "train": {**TINY_CFG["train"], "steps": steps, "eval_every": steps, "ckpt_every": steps}}
    path = tmp_path / "vae.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_train_export_reload_and_eval(tmp_path, capsys):
    data = write_toy_sequences(tmp_path / "data", {"00": 4, "01": 2})
    assert main(["train", "vae", "--config", str(write_config(tmp_path, data, 40)), "--no-progress"]) == 0
    records = [json.loads(x) for x in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    losses = [r["loss"] for r in records if "loss" in r]
    assert losses[-1] < 0.7 * losses[0]
    model = load_vae(tmp_path / "run" / "model", "cpu", "kitti")
    assert model.cfg.channels == (8, 16)
    capsys.readouterr()
    assert main(["vae", "eval", "--model", str(tmp_path / "run" / "model"), "--data", str(data),
                 "--sequences", "01"]) == 0
    scores = json.loads(capsys.readouterr().out)
    for key in ("voxel_accuracy", "iou", "miou", "split_accuracy_d5", "split_accuracy_d6", "encode_ms"):
        assert key in scores
    assert scores["split_accuracy_d6"] > 0.75 and scores["voxel_accuracy"] > 0.3 and scores["iou"] > 0.4
    with pytest.raises(CheckpointError, match="indoor"):
        load_vae(tmp_path / "run" / "model", "cpu", "indoor")


def test_torchrun_ddp_two_processes(tmp_path):
    data = write_toy_sequences(tmp_path / "data", {"00": 4, "01": 2})
    torchrun = shutil.which("torchrun", path=str(Path(sys.executable).parent))
    result = subprocess.run([torchrun, "--standalone", "--nproc_per_node", "2", "-m", "olsd_ros.cli.main", "train",
                             "vae", "--config", str(write_config(tmp_path, data, 4)), "--no-progress"],
                            capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    model = load_vae(tmp_path / "run" / "model", "cpu")
    assert model is not None
    config = yaml.safe_load((tmp_path / "run" / "model" / "config.yaml").read_text())
    assert config["provenance"]["world_size"] == 2
