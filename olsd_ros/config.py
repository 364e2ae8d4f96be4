"""Config helpers every layer uses: the config error, key and type checking, the device a name resolves to."""

from __future__ import annotations

from dataclasses import fields
from types import UnionType
from typing import Any, TypeVar, Union, get_args, get_origin, get_type_hints

import torch

from olsd_ros.errors import OlsdError

T = TypeVar("T")


class ConfigError(OlsdError):
    """A training config is missing a key, has an unknown one, or a value of the wrong kind."""


def bf16_supported(device: torch.device) -> bool:
    """Whether `device` runs bfloat16 GEMMs natively (a CUDA device that supports bf16, a CPU with AVX512-BF16
    or AMX); elsewhere they are emulated and slower than float32."""
    if device.type == "cuda":
        return torch.cuda.is_bf16_supported()
    return device.type == "cpu" and (torch.cpu._is_avx512_bf16_supported() or torch.cpu._is_amx_tile_supported())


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


def dataclass_from(cls: type[T], values: dict[str, Any], where: str) -> T:
    """An instance of dataclass `cls` from a YAML mapping: unknown keys refused, every value checked against its
    field's annotation (bool, int, float, str, Any, dict, tuples, their unions with None; YAML lists become
    tuples, ints pass as floats); ConfigError naming the key and what it should be."""
    checked(values, {f.name for f in fields(cls)}, where)  # type: ignore[arg-type]
    hints = get_type_hints(cls)
    return cls(**{key: _typed(value, hints[key], f"{where}: {key}") for key, value in values.items()})


def _typed(value: Any, kind: Any, where: str) -> Any:
    origin, args = get_origin(kind), get_args(kind)
    if origin in (Union, UnionType):
        if value is None and type(None) in args:
            return None
        options = [a for a in args if a is not type(None)]
        errors = []
        for option in options:
            try:
                return _typed(value, option, where)
            except ConfigError as exc:
                errors.append(str(exc))
        raise ConfigError(errors[0] if len(options) == 1 else f"{where}: {value!r} is none of {kind}")
    if origin is tuple:
        if not isinstance(value, list | tuple):
            raise ConfigError(f"{where}: expected a list, got {value!r}")
        items = args[:1] * len(value) if len(args) == 2 and args[1] is Ellipsis else args
        if len(items) != len(value):
            raise ConfigError(f"{where}: expected {len(items)} values, got {len(value)}")
        return tuple(_typed(v, k, f"{where}[{i}]") for i, (v, k) in enumerate(zip(value, items, strict=True)))
    if kind is Any or origin is dict or kind is dict:
        return value
    if kind is bool:
        ok = isinstance(value, bool)
    elif kind is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif kind is float:
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        value = float(value) if ok else value
    else:
        ok = isinstance(value, kind)
    if not ok:
        raise ConfigError(f"{where}: expected {getattr(kind, '__name__', kind)}, got {value!r}")
    return value
