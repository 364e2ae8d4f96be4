"""Row maps between the dual graph of depth d (fine) and that of depth d-1 (coarse): the data the graph
resampling layers (olsd_ros.nn.resample) move features along."""

from __future__ import annotations

from dataclasses import dataclass

import torch


@dataclass(frozen=True)
class GraphResample:
    """Row maps between a fine graph (num_fine rows) and a coarse graph (num_coarse rows).

    keep_fine, keep_coarse: int64 [K], fine row keep_fine[k] is the same node as coarse row keep_coarse[k];
    child_rows: int64 [M, 8], the fine rows of the children of the coarse node at row parent_rows[m] ([M]).
    Every fine row appears once in keep_fine or child_rows, every coarse row once in keep_coarse or parent_rows.
    """

    keep_fine: torch.Tensor
    keep_coarse: torch.Tensor
    child_rows: torch.Tensor
    parent_rows: torch.Tensor
    num_fine: int
    num_coarse: int

    def __post_init__(self) -> None:
        k, m = self.keep_fine.shape[0], self.parent_rows.shape[0]
        if self.keep_coarse.shape != (k,) or self.child_rows.shape != (m, 8):
            raise ValueError(f"shapes disagree: keep_fine {tuple(self.keep_fine.shape)}, keep_coarse "
                             f"{tuple(self.keep_coarse.shape)}, child_rows {tuple(self.child_rows.shape)}, "
                             f"parent_rows {tuple(self.parent_rows.shape)}")
        if k + 8 * m != self.num_fine or k + m != self.num_coarse:
            raise ValueError(f"K={k}, M={m} do not give num_fine={self.num_fine}, num_coarse={self.num_coarse}")

    @classmethod
    def contiguous(cls, keep_coarse: torch.Tensor, parent_rows: torch.Tensor, num_coarse: int) -> GraphResample:
        """The fine layout [K shared leaves | 8 children of parent_rows[0] | 8 of parent_rows[1] | ...]."""
        k, m = keep_coarse.shape[0], parent_rows.shape[0]
        rows = torch.arange(k + 8 * m, device=keep_coarse.device)
        return cls(rows[:k], keep_coarse, rows[k:].view(m, 8), parent_rows, k + 8 * m, num_coarse)

    def validate(self) -> None:
        """Raise ValueError unless the maps partition both graphs' rows (synchronises on CUDA; for tests)."""
        for name, rows, n in (("fine", torch.cat([self.keep_fine, self.child_rows.flatten()]), self.num_fine),
                              ("coarse", torch.cat([self.keep_coarse, self.parent_rows]), self.num_coarse)):
            if rows.numel() and (rows.min() < 0 or rows.max() >= n):
                raise ValueError(f"{name} rows out of range 0..{n - 1}")
            if not torch.equal(torch.bincount(rows, minlength=n), torch.ones(n, dtype=torch.long, device=rows.device)):
                raise ValueError(f"{name} rows are not covered exactly once")

    def to(self, device: torch.device | str) -> GraphResample:
        return GraphResample(self.keep_fine.to(device), self.keep_coarse.to(device), self.child_rows.to(device),
                             self.parent_rows.to(device), self.num_fine, self.num_coarse)
