"""A seeded, resumable, rank-sharded sampler yielding virtual indices.

Virtual index v = epoch * n + i (i the dataset item): datasets take `v % n` as the item and `v`
as the seed of any augmentation, so a run is reproducible and resumable at any step.
"""

from __future__ import annotations

from collections.abc import Iterator

import torch
from torch.utils.data import Sampler


class VirtualIndexSampler(Sampler[int]):
    """Endless stream of per-epoch permutations (seeded by seed + epoch), sharded over ranks."""

    def __init__(self, n: int, seed: int, rank: int = 0, world_size: int = 1, start: int = 0) -> None:
        if n < world_size:
            raise ValueError(f"{n} items cannot be split over {world_size} ranks")
        self.n, self.seed, self.rank, self.world = n, seed, rank, world_size
        self.per_rank = n // world_size
        self.start = start  # number of samples this rank has already consumed

    def __iter__(self) -> Iterator[int]:
        epoch, offset = divmod(self.start, self.per_rank)
        while True:
            g = torch.Generator().manual_seed(self.seed * 1_000_003 + epoch)
            perm = torch.randperm(self.n, generator=g)[self.rank :: self.world][: self.per_rank]
            for i in perm[offset:].tolist():
                yield epoch * self.n + i
            epoch, offset = epoch + 1, 0
