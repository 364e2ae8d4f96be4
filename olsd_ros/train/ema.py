"""Exponential moving average of model weights."""

from __future__ import annotations

import copy

import torch
from torch import nn


class EMA:
    """Keeps `shadow`, a frozen copy of a model whose weights follow decay * shadow + (1 - decay) * model."""

    def __init__(self, model: nn.Module, decay: float) -> None:
        self.decay = decay
        self.shadow = copy.deepcopy(model).eval().requires_grad_(False)

    @torch.no_grad()
    def update(self, model: nn.Module) -> None:
        for s, p in zip(self.shadow.state_dict().values(), model.state_dict().values(), strict=True):
            if s.dtype.is_floating_point:
                s.lerp_(p.detach(), 1.0 - self.decay)
            else:
                s.copy_(p)
