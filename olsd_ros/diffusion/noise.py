"""Seeded Gaussian noise on any device, from an explicit generator."""

from __future__ import annotations

import torch

_MIX = 6364136223846793005  # an odd 64-bit multiplier: forked seeds land far from the parent's


def randn(shape: torch.Size | tuple[int, ...], generator: torch.Generator | None, device: torch.device | str,
          dtype: torch.dtype = torch.float32) -> torch.Tensor:
    """Standard normal noise of `shape` on `device`; drawn on the generator's device, then moved if needed."""
    if generator is None:
        return torch.randn(shape, device=device, dtype=dtype)
    noise = torch.randn(shape, generator=generator, device=generator.device, dtype=dtype)
    return noise.to(device)


def fork_generator(generator: torch.Generator | None) -> torch.Generator | None:
    """An independent generator seeded from `generator`'s initial seed, leaving `generator`'s stream untouched."""
    if generator is None:
        return None
    seed = (generator.initial_seed() * _MIX + 1) % (1 << 63)
    return torch.Generator(device=generator.device).manual_seed(seed)
