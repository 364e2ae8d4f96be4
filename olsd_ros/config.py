"""Config helpers every layer uses: the config error, key checking, and the device a name resolves to."""

from __future__ import annotations

from typing import Any

import torch

from olsd_ros.errors import OlsdError


class ConfigError(OlsdError):
    """A training config is missing a key, has an unknown one, or a value of the wrong kind."""


def resolve_device(name: str) -> torch.device:
    """'auto' -> cuda when available else cpu; otherwise the named device (error if CUDA is absent)."""
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(f"device {name!r} requested but CUDA is not available; use 'cpu' or 'auto'")
    try:
        return torch.device(name)
    except RuntimeError:
        raise ConfigError(f"unknown device {name!r}; use auto, cpu or cuda[:N]") from None


def checked(values: dict[str, Any], known: Any, where: str) -> dict[str, Any]:
    """`values` if all its keys are `known`; ConfigError naming the unknown ones otherwise."""
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown}; known: {sorted(known)}")
    return values
