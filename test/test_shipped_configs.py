"""Every training config shipped in olsd_ros/configs loads (stage known, train keys valid), and the refine and
LMSCNet ones describe a network that builds for their spec (what `olsd train` checks before reading data)."""

from pathlib import Path

import pytest

from olsd_ros.cli.train import TASKS
from olsd_ros.lmscnet.task import network_config
from olsd_ros.refine.config import RefineConfig
from olsd_ros.refine.task import DATA_KEYS as REFINE_DATA_KEYS
from olsd_ros.spec import get_spec
from olsd_ros.train.config import load_config

CONFIG_DIR = Path(__file__).resolve().parents[1] / "olsd_ros" / "configs"
CONFIGS = sorted(p for p in CONFIG_DIR.glob("*.yaml") if not p.name.startswith("bench"))
BENCH_CONFIGS = sorted(CONFIG_DIR.glob("bench*.yaml"))


@pytest.mark.parametrize("path", BENCH_CONFIGS, ids=lambda p: p.name)
def test_shipped_bench_config_loads(path):
    from olsd_ros.bench.config import load_bench_config

    cfg = load_bench_config(path, CONFIG_DIR.parents[1])
    assert cfg.scenes and all(s.generation.steps for s in cfg.scenes)


def test_models_override_replaces_one_scene_and_names_bad_input():
    from olsd_ros.bench.config import BenchConfigError, load_bench_config, with_models

    cfg = load_bench_config(CONFIG_DIR / "bench.yaml", CONFIG_DIR.parents[1])
    other = with_models(cfg, ["kitti=runs/candidate"])
    assert other.scene("kitti").models == "runs/candidate"
    assert other.scene("indoor").models == cfg.scene("indoor").models and other.real == cfg.real
    with pytest.raises(BenchConfigError, match="expected SCENE=DIR"):
        with_models(cfg, ["runs/candidate"])
    with pytest.raises(BenchConfigError, match="no scene 'street'"):
        with_models(cfg, ["street=runs/candidate"])


def test_the_configs_are_found():
    assert len(CONFIGS) > 20 and any(p.name == "refine_kitti_keep.yaml" for p in CONFIGS)


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_shipped_config_loads(path):
    cfg = load_config(path)
    assert cfg.stage in TASKS, f"{path.name}: unknown stage {cfg.stage}"
    spec = get_spec(cfg.spec)
    if cfg.stage == "refine":
        assert set(cfg.data) <= set(REFINE_DATA_KEYS)
        config = RefineConfig.from_dict({"grid": list(spec.grid), "num_classes": spec.num_classes,
                                         **dict(cfg.model)})
        assert config.build().num_classes == spec.num_classes
    if cfg.stage in ("lmscnet", "segment"):
        assert network_config(cfg.model, spec, cfg.stage).build().height == spec.grid[2]
