import json
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
import torch
import yaml
from safetensors.torch import save_file
from toy_scenes import toy_grid, write_toy_sequences

from olsd_ros.checkpoint import CheckpointError, read_config, sha256_of
from olsd_ros.cli.main import main
from olsd_ros.latent.model import LatentModel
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


def write_config(tmp_path: Path, data: Path, steps: int, depth_stop: int = 5, run: str = "run",
                 **model) -> Path:
    cfg = {**TINY_CFG, "out": str(tmp_path / run), "data": {**TINY_CFG["data"], "root": str(data)},
           "model": {**TINY_CFG["model"], "depth_stop": depth_stop, **model},
           "train": {**TINY_CFG["train"], "steps": steps, "eval_every": steps, "ckpt_every": steps}}
    path = tmp_path / f"{run}.yaml"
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


def test_decoder_training_keeps_the_encoder_and_its_latent_models(tmp_path, capsys):
    data = write_toy_sequences(tmp_path / "data", {"00": 4, "01": 2})
    assert main(["train", "vae", "--config", str(write_config(tmp_path, data, 10)), "--no-progress"]) == 0
    source_dir = tmp_path / "run" / "model"
    config = write_config(tmp_path, data, 10, run="decoder", encoder_from=str(source_dir))
    assert main(["train", "vae", "--config", str(config), "--init-from", str(source_dir), "--no-progress"]) == 0
    source, tuned = load_vae(source_dir), load_vae(tmp_path / "decoder" / "model")
    a, b = source.state_dict(), tuned.state_dict()
    assert all(torch.equal(a[k], b[k]) for k in source.encoder_state())
    assert any(not torch.equal(a[k], b[k]) for k in a if k not in source.encoder_state())
    grid = grid_batch(3)
    assert torch.equal(source.encode(grid)[0].mean, tuned.encode(grid)[0].mean)

    sha = read_config(source_dir)["weights"]["sha256"]
    assert read_config(tmp_path / "decoder" / "model")["model"]["encoder_from"]["vae_sha256"] == sha
    LatentModel.check_vae(SimpleNamespace(vae_sha256=sha), tmp_path / "decoder" / "model")  # accepted
    own = read_config(tmp_path / "decoder" / "model")["weights"]["sha256"]  # latents encoded by the kept encoder
    LatentModel.check_vae(SimpleNamespace(vae_sha256=own), tmp_path / "decoder" / "model")  # accepted too
    with pytest.raises(CheckpointError, match="neither is nor keeps the encoder"):
        LatentModel.check_vae(SimpleNamespace(vae_sha256="0" * 64), tmp_path / "decoder" / "model")

    # an encoder changed after training is refused on load, even with the file checksum brought up to date
    stage = tmp_path / "decoder" / "model"
    state = {k: v.clone() for k, v in b.items()}
    state["to_moments.weight"] += 0.1
    save_file(state, str(stage / "model.safetensors"))
    meta = yaml.safe_load((stage / "config.yaml").read_text())
    meta["weights"]["sha256"] = sha256_of(stage / "model.safetensors")
    (stage / "config.yaml").write_text(yaml.safe_dump(meta))
    with pytest.raises(CheckpointError, match="encoder weights are not those"):
        load_vae(stage)

    wider = write_config(tmp_path, data, 10, run="wider", encoder_from=str(source_dir), channels=[16, 16])
    capsys.readouterr()
    assert main(["train", "vae", "--config", str(wider), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "encoder_from" in err and "same sizes" in err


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


def test_a_wider_decoder_on_the_kept_encoder(tmp_path, capsys):
    """decoder_channels / decoder_patch_hidden size the decoder alone: the encoder is still the source's, so are
    the latents; --init-from starts the decoder's unresized tensors from the source and names the fresh ones."""
    data = write_toy_sequences(tmp_path / "data", {"00": 4, "01": 2})
    assert main(["train", "vae", "--config", str(write_config(tmp_path, data, 10)), "--no-progress"]) == 0
    source_dir = tmp_path / "run" / "model"
    hidden = TINY["patch_hidden"] * 2
    config = write_config(tmp_path, data, 10, run="wide", encoder_from=str(source_dir),
                          decoder_patch_hidden=hidden)
    assert main(["train", "vae", "--config", str(config), "--init-from", str(source_dir), "--no-progress"]) == 0
    source, wide = load_vae(source_dir), load_vae(tmp_path / "wide" / "model")
    assert wide.cfg.decoder_patch_hidden == hidden and wide.patch_decoder.hidden == hidden
    assert wide.cfg.encoder_sizes() == source.cfg.encoder_sizes() and wide.cfg != source.cfg
    grid = grid_batch(4)
    assert torch.equal(source.encode(grid)[0].mean, wide.encode(grid)[0].mean)
    fresh = read_config(tmp_path / "wide" / "model")["provenance"]["init_from"]["fresh"]
    assert fresh and all(k.startswith("patch_decoder.") for k in fresh)
    assert "patch_decoder.conv2.bias" not in fresh  # its shape (classes) did not change: it came from the source

    a, b = source.state_dict(), wide.state_dict()
    first = {k: b[k] for k in b if k not in a or a[k].shape != b[k].shape}
    assert sorted(first) == sorted(fresh)
    assert wide.decode(wide.encode(grid)[0].mean, wide.encode(grid)[1]).voxel_logits.shape[1] == KITTI.num_classes

    graph = write_config(tmp_path, data, 10, run="graph", encoder_from=str(source_dir),
                         decoder_channels=[c * 2 for c in TINY["channels"]])
    assert main(["train", "vae", "--config", str(graph), "--no-progress"]) == 0
    wider = load_vae(tmp_path / "graph" / "model")
    assert wider.cfg.decoder_channel(6) == 2 * wider.cfg.channel(6)
    assert torch.equal(source.encode(grid)[0].mean, wider.encode(grid)[0].mean)
    capsys.readouterr()


def test_bf16_patch_decoding_is_the_float32_map_at_inference_only(monkeypatch):
    """low_precision: float32 logits close to the float32 decoder's (same argmax almost everywhere), training
    untouched; use_bf16_decoding turns it on only where bf16_supported says the device runs bf16 natively."""
    import olsd_ros.vae.model as vae_model
    from olsd_ros.nn import PatchDecoder

    torch.manual_seed(0)
    decoder = PatchDecoder(32, 20, (4, 4, 1), hidden=32).eval()
    z = torch.randn(512, 32)
    with torch.no_grad():
        full = decoder(z)
        decoder.low_precision = True
        low = decoder(z)
    assert low.dtype == torch.float32 and low.shape == full.shape == (512, 20, 4, 4, 1)
    assert not torch.equal(low, full)  # the GEMMs did run in bfloat16
    assert (low - full).abs().max() < 0.05 * full.abs().max()
    assert (low.argmax(1) == full.argmax(1)).float().mean() > 0.97
    decoder.train()
    assert torch.equal(decoder(z), full)  # training stays float32
    model = GraphVAE(VAEConfig(20, (4, 4, 1), depth_stop=5, **{**TINY, "channels": (8, 16)}))
    monkeypatch.setattr(vae_model, "bf16_supported", lambda device: False)
    assert not model.use_bf16_decoding(True) and not model.patch_decoder.low_precision
    monkeypatch.setattr(vae_model, "bf16_supported", lambda device: True)
    assert model.use_bf16_decoding(True) and model.patch_decoder.low_precision
    assert not model.use_bf16_decoding(False)


def test_a_model_dirs_decoder_bf16_is_read_and_checked(tmp_path):
    from olsd_ros.errors import OlsdError
    from olsd_ros.models_dir import decoder_bf16

    assert not decoder_bf16(tmp_path)  # no defaults.yaml: float32
    (tmp_path / "defaults.yaml").write_text("decoder_bf16: true\n")
    assert decoder_bf16(tmp_path)
    (tmp_path / "defaults.yaml").write_text("decoder_bf16: yes please\n")
    with pytest.raises(OlsdError, match="decoder_bf16 must be true or false"):
        decoder_bf16(tmp_path)
