import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import yaml
from toy_task import ToyTask

from olsd_ros.checkpoint import CheckpointError, load_model
from olsd_ros.config import ConfigError
from olsd_ros.train.config import load_config
from olsd_ros.train.sampler import VirtualIndexSampler
from olsd_ros.train.trainer import Trainer

pytestmark = pytest.mark.slow  # training: `make test-all`

HERE = Path(__file__).resolve().parent


def write_config(path: Path, out: Path, steps: int = 60, workers: int = 0) -> Path:
    cfg = {"stage": "toy", "spec": "kitti", "seed": 3, "device": "cpu", "out": str(out),
           "train": {"steps": steps, "batch_size": 8, "lr": 0.01, "warmup_steps": 5, "ema_decay": 0.9,
                     "num_workers": workers, "eval_every": 20, "ckpt_every": 20, "log_every": 10}}
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_max_wall_s_stops_evaluates_and_exports_early(tmp_path):
    path = write_config(tmp_path / "c.yaml", tmp_path / "run")
    raw = yaml.safe_load(path.read_text())
    raw["train"]["max_wall_s"] = 1e-9  # reached by the first step
    path.write_text(yaml.safe_dump(raw))
    model_dir = Trainer(load_config(path), ToyTask(), progress=False).fit()
    config, _ = load_model(model_dir, "toy")
    assert config["provenance"]["steps"] == 1 and config["provenance"]["train"]["max_wall_s"] == 1e-9
    last = json.loads((tmp_path / "run" / "metrics.jsonl").read_text().splitlines()[-1])
    assert last["step"] == 1 and last["stopped_at_wall_s"] >= 0 and "val/mse" in last
    assert yaml.safe_load((tmp_path / "run" / "train_state" / "state.yaml").read_text())["step"] == 1
    raw["train"]["max_wall_s"] = None  # the budget lifted: --resume goes on to train.steps
    path.write_text(yaml.safe_dump(raw))
    model_dir = Trainer(load_config(path), ToyTask(), progress=False).fit(resume=True)
    assert load_model(model_dir, "toy")[0]["provenance"]["steps"] == 60


def test_train_overrides_replace_the_budget_and_are_checked(tmp_path):
    path = write_config(tmp_path / "c.yaml", tmp_path / "run")
    assert load_config(path).train.max_wall_s is None
    cfg = load_config(path, {"seed": 9}, {"max_wall_s": 120.0, "steps": None})
    assert cfg.train.max_wall_s == 120.0 and cfg.train.steps == 60 and cfg.seed == 9
    with pytest.raises(ConfigError, match="max_wall_s"):
        load_config(path, None, {"max_wall_s": 0})
    with pytest.raises(ConfigError, match="max_wall_s"):
        load_config(path, None, {"max_wall_s": -5})


def test_sampler_is_seeded_sharded_and_resumable():
    full = VirtualIndexSampler(10, seed=1)
    it = iter(full)
    first = [next(it) for _ in range(25)]
    assert sorted(v % 10 for v in first[:10]) == list(range(10)) and first[10] >= 10
    it = iter(VirtualIndexSampler(10, seed=1, start=13))
    assert [next(it) for _ in range(12)] == first[13:25]
    r0, r1 = iter(VirtualIndexSampler(10, 1, 0, 2)), iter(VirtualIndexSampler(10, 1, 1, 2))
    a, b = [next(r0) for _ in range(5)], [next(r1) for _ in range(5)]
    assert not set(a) & set(b) and len(set(a) | set(b)) == 10


def test_trains_exports_and_verifies(tmp_path):
    cfg = load_config(write_config(tmp_path / "c.yaml", tmp_path / "run", workers=2))
    model_dir = Trainer(cfg, ToyTask(), progress=False).fit()
    records = [json.loads(line) for line in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    evals = [r["val/mse"] for r in records if "val/mse" in r]
    assert len(evals) == 3 and evals[-1] < 0.5 * evals[0]
    config, state = load_model(model_dir, "toy", "kitti")
    assert config["provenance"]["steps"] == 60 and config["model"] == {"hidden": 16}
    assert set(state) == set(ToyTask().build_model().state_dict())
    with pytest.raises(CheckpointError, match="expected 'vae'"):
        load_model(model_dir, "vae")
    with pytest.raises(CheckpointError, match="indoor"):
        load_model(model_dir, "toy", "indoor")
    weights = model_dir / "model.safetensors"
    weights.write_bytes(weights.read_bytes()[:-10])
    with pytest.raises(CheckpointError, match="sha256"):
        load_model(model_dir, "toy")


def test_resume_matches_uninterrupted_run(tmp_path):
    straight = Trainer(load_config(write_config(tmp_path / "a.yaml", tmp_path / "a")), ToyTask(), progress=False)
    straight.fit()
    def interrupt(metrics: dict) -> None:
        if metrics["step"] == 40:
            raise KeyboardInterrupt  # after the step-20 checkpoint, before the step-40 one

    cfg_b = write_config(tmp_path / "b.yaml", tmp_path / "b")
    with pytest.raises(KeyboardInterrupt):
        Trainer(load_config(cfg_b), ToyTask(), progress=False).fit(on_eval=interrupt)
    log = tmp_path / "b" / "metrics.jsonl"
    cut_off = log.read_text().splitlines()
    resumed = Trainer(load_config(cfg_b), ToyTask(), progress=False)
    calls, forward = [], resumed.forward
    resumed.forward = lambda model, batch: (calls.append(1), forward(model, batch))[1]
    resumed.fit(resume=True)
    assert resumed.step == 60 and len(calls) == 40  # from the step-20 checkpoint, not from scratch
    records = [(json.loads(x)["step"], "val/mse" in x) for x in log.read_text().splitlines()]
    assert records == sorted(set(records)) and records[-1] == (60, True)  # steps past the checkpoint logged once
    kept = [x for x in cut_off if json.loads(x)["step"] <= 20]
    assert log.read_text().splitlines()[:len(kept)] == kept and 40 in [json.loads(x)["step"] for x in cut_off]
    for a, b in zip(straight.model.state_dict().values(), resumed.model.state_dict().values(), strict=True):
        torch.testing.assert_close(a, b)


def test_config_errors(tmp_path):
    (tmp_path / "bad.yaml").write_text("stage: vae\ntrain: {stepz: 3}\n")
    with pytest.raises(ConfigError, match="stepz"):
        load_config(tmp_path / "bad.yaml")
    with pytest.raises(ConfigError, match="no such"):
        load_config(tmp_path / "missing.yaml")


def test_torchrun_two_processes(tmp_path):
    torchrun = shutil.which("torchrun", path=str(Path(sys.executable).parent))
    assert torchrun, "torchrun missing from the venv"
    cfg = write_config(tmp_path / "c.yaml", tmp_path / "ddp", steps=20)
    result = subprocess.run([torchrun, "--standalone", "--nproc_per_node", "2", str(HERE / "toy_task.py"), str(cfg)],
                            capture_output=True, text=True, timeout=240, cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    config, _ = load_model(tmp_path / "ddp" / "model", "toy")
    assert config["provenance"]["world_size"] == 2 and config["provenance"]["steps"] == 20


def test_init_from_starts_from_trained_weights_and_records_them(tmp_path):
    first = Trainer(load_config(write_config(tmp_path / "a.yaml", tmp_path / "a", steps=40)), ToyTask(),
                    progress=False).fit()
    cfg = load_config(write_config(tmp_path / "b.yaml", tmp_path / "b", steps=20))
    trainer = Trainer(cfg, ToyTask(), progress=False)

    def val_mse() -> float:
        with torch.no_grad():  # as Trainer.evaluate calls it
            return trainer.task.evaluate(trainer.model, iter([next(trainer.loader(trainer.val_set, 0, 7))]),
                                         trainer.device)["mse"]

    start_mse = val_mse()
    trainer.load_init(first)
    warm_mse = val_mse()
    assert warm_mse < 0.5 * start_mse  # the trained weights, not a fresh init
    model_dir = trainer.fit(init_from=None)
    meta, _ = load_model(model_dir, "toy")
    init = meta["provenance"]["init_from"]
    assert init["dir"] == str(first) and init["steps"] == 40 and len(init["sha256"]) == 64
    with pytest.raises(CheckpointError, match="expected 'toy'"):
        Trainer(cfg, ToyTask(), progress=False).load_init(HERE.parent / "models" / "kitti" / "vae")


def test_throughput_times_steps_and_writes_nothing(tmp_path):
    from olsd_ros.train.throughput import measure

    trainer = Trainer(load_config(write_config(tmp_path / "c.yaml", tmp_path / "run")), ToyTask(), progress=False)
    before = trainer.model.state_dict()["0.weight"].clone()
    result = measure(trainer, steps=3, warmup=1, profile_rows=5)
    assert result.steps == 3 and min(result.data_s, result.forward_s, result.backward_s) > 0
    assert result.step_s == pytest.approx(result.data_s + result.forward_s + result.backward_s)
    assert result.steps_per_s == pytest.approx(1.0 / result.step_s)
    assert result.mean_step_s >= min(result.data_s, result.forward_s, result.backward_s)
    assert result.params == result.trainable == 3 * 16 + 16 + 16 * 2 + 2
    assert "Self CPU" in result.profile  # the profiler's table
    assert not torch.equal(before, trainer.model.state_dict()["0.weight"])  # the steps did train
    assert not (tmp_path / "run").exists()
    with pytest.raises(ValueError, match="steps"):
        measure(trainer, steps=0)


def test_train_cli_throughput(tmp_path, capsys):
    from olsd_ros.cli.main import main

    cfg = yaml.safe_load((HERE.parent / "olsd_ros" / "configs" / "vae_tiny.yaml").read_text())
    from toy_scenes import write_toy_sequences

    data = write_toy_sequences(tmp_path / "data", {"00": 4, "01": 2})
    cfg = {**cfg, "out": str(tmp_path / "run"), "data": {**cfg["data"], "root": str(data)}}
    path = tmp_path / "vae.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert main(["train", "vae", "--config", str(path), "--throughput", "2", "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "steps measured: 2" in out and "steps/s" in out and "forward" in out
    assert not (tmp_path / "run").exists()
    assert main(["train", "vae", "--config", str(path), "--throughput", "2", "--resume"]) == 2
    assert "--throughput" in capsys.readouterr().err
