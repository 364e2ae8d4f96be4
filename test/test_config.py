"""The one config helper (olsd_ros/config.py): unknown keys and values of the wrong type are refused by name."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from olsd_ros.config import ConfigError, dataclass_from
from olsd_ros.latent.config import LatentConfig
from olsd_ros.structure.config import StructureConfig


@dataclass(frozen=True)
class Example:
    steps: int = 1
    lr: float = 0.1
    name: str = "x"
    flag: bool = False
    clip: float | None = None
    channels: tuple[int, ...] = (1,)
    pair: tuple[float, float] = (0.0, 1.0)


def test_values_are_checked_and_lists_become_tuples():
    e = dataclass_from(Example, {"steps": 3, "lr": 1, "clip": None, "channels": [4, 8], "pair": [1, 2.5]}, "ex")
    assert e == Example(steps=3, lr=1.0, clip=None, channels=(4, 8), pair=(1.0, 2.5))
    assert isinstance(e.lr, float) and dataclass_from(Example, {"clip": 2}, "ex").clip == 2.0


@pytest.mark.parametrize(("values", "message"), [
    ({"steps": "3"}, "ex: steps: expected int, got '3'"),
    ({"steps": True}, "ex: steps: expected int"),
    ({"lr": "1e-3"}, "ex: lr: expected float, got '1e-3'"),  # YAML 1.1 reads 1e-3 as a string
    ({"flag": 1}, "ex: flag: expected bool"),
    ({"channels": 4}, "ex: channels: expected a list"),
    ({"channels": [4, "8"]}, r"ex: channels\[1\]: expected int"),
    ({"pair": [1.0]}, "ex: pair: expected 2 values"),
    ({"clip": "none"}, "ex: clip: expected float"),
    ({"stpes": 3}, r"ex: unknown key\(s\) \['stpes'\]"),
])
def test_bad_values_are_refused_by_name(values, message):
    with pytest.raises(ConfigError, match=message):
        dataclass_from(Example, values, "ex")


def test_stage_configs_use_it():
    assert LatentConfig.from_dict({"channels": [16, 32], "cond_channels": 28}).channels == (16, 32)
    with pytest.raises(ConfigError, match="latent model: cond_channels: expected int"):
        LatentConfig.from_dict({"cond_channels": 2.5})
    with pytest.raises(ConfigError, match="structure model: condition"):
        StructureConfig.from_dict({"condition": "hit"})
