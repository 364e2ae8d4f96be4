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

CONFIGS = sorted(p for p in (Path(__file__).resolve().parents[1] / "olsd_ros" / "configs").glob("*.yaml")
                 if p.name != "bench.yaml")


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
