"""(completion, visibility, target, keep[, evidence]) items of a refinement cache (cache.py), as the refinement
head trains. keep: the class the keep term pulls an unscored candidate toward, the completion's own, but empty where
the front end's completion filled the voxel (a cache with `filled`): the fill may add geometry where it is scored,
never where nothing is.

Items are indexed by virtual index (olsd_ros.train.sampler); v seeds a random mirror in y and, with `crop`
(cx, cy), a random crop in x, y (the head is fully convolutional: crops train it cheaper).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch.utils.data import Dataset

from olsd_ros.refine.cache import RefineCacheError, frame_file, has_evidence, read_index

Item = tuple[torch.Tensor, ...]


class RefinePairs(Dataset):
    """Cached frames of `sequences`; items uint8 [X, Y, Z] (or [cx, cy, Z] cropped) completion, visibility,
    target, keep (module doc), and with `evidence` the decoder's evidence uint8 [X, Y, Z, 2]."""

    def __init__(self, cache: str | Path, sequences: list[str], upstream: dict[str, str], augment: bool = True,
                 seed: int = 0, crop: tuple[int, int] | None = None, evidence: bool = False) -> None:
        index = read_index(cache)
        if index["upstream"] != upstream:
            raise RefineCacheError(f"{cache}: made from other models than the config's data.model; rebuild it")
        if evidence and not has_evidence(index):
            raise RefineCacheError(f"{cache}: holds no decoder evidence, which this head reads; use a new cache")
        self.files = sorted(p for s in sequences for p in frame_file(cache, s, 0).parent.glob("*.npz"))
        if not self.files:
            raise RefineCacheError(f"{cache}: no cached frames of sequences {sequences}")
        self.augment, self.seed, self.crop, self.evidence = augment, seed, crop, evidence

    def __len__(self) -> int:
        return len(self.files)

    def load(self, i: int) -> tuple[np.ndarray, ...]:
        """completion, visibility, target, keep (and evidence) of cached frame i."""
        with np.load(self.files[i]) as z:
            completion, visibility, target = z["completion"], z["visibility"], z["target"]
            keep = np.where(z["filled"], 0, completion).astype(np.uint8) if "filled" in z else completion
            return (completion, visibility, target, keep, *((z["evidence"],) if self.evidence else ()))

    def __getitem__(self, v: int) -> Item:
        arrays = self.load(v % len(self.files))
        rng = np.random.default_rng((self.seed, v))
        if self.augment and rng.random() < 0.5:
            arrays = tuple(a[:, ::-1] for a in arrays)
        if self.crop is not None:
            (cx, cy), (x, y, _) = self.crop, arrays[0].shape
            x0, y0 = int(rng.integers(0, x - cx + 1)), int(rng.integers(0, y - cy + 1))
            arrays = tuple(a[x0:x0 + cx, y0:y0 + cy] for a in arrays)
        return tuple(torch.from_numpy(np.ascontiguousarray(a)) for a in arrays)  # type: ignore[return-value]
