"""A tiny regression task for trainer tests: learn y = W x from seeded random items."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from typing import Any

import torch
from torch import nn
from torch.utils.data import Dataset

W = torch.tensor([[1.0, -2.0, 0.5], [0.0, 3.0, -1.0]])


class ToyData(Dataset):
    def __init__(self, n: int, salt: int) -> None:
        self.n, self.salt = n, salt

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, v: int) -> tuple[torch.Tensor, torch.Tensor]:
        g = torch.Generator().manual_seed(self.salt * 100_003 + v % self.n)
        x = torch.randn(3, generator=g)
        noise = 0.01 * torch.randn(2, generator=torch.Generator().manual_seed(v))  # differs per epoch
        return x, W @ x + noise


class ToyTask:
    def build_model(self) -> nn.Module:
        return nn.Sequential(nn.Linear(3, 16), nn.Tanh(), nn.Linear(16, 2))

    def datasets(self) -> tuple[Dataset, Dataset]:
        return ToyData(64, 1), ToyData(16, 2)

    def collate(self, items: list[Any]) -> tuple[torch.Tensor, torch.Tensor]:
        return torch.stack([i[0] for i in items]), torch.stack([i[1] for i in items])

    def loss(self, model: nn.Module, batch: Any, device: torch.device) -> tuple[torch.Tensor, dict[str, float]]:
        x, y = (t.to(device) for t in batch)
        loss = ((model(x) - y) ** 2).mean()
        return loss, {"mse": loss.item()}

    def evaluate(self, model: nn.Module, batches: Iterator[Any], device: torch.device) -> dict[str, float]:
        errs = [float(((model(x.to(device)) - y.to(device)) ** 2).mean()) for x, y in batches]
        return {"mse": sum(errs) / len(errs)}

    def model_config(self) -> dict[str, Any]:
        return {"hidden": 16}


if __name__ == "__main__":  # torchrun entry for the DDP test: python toy_task.py CONFIG
    from olsd_ros.train.config import load_config
    from olsd_ros.train.trainer import Trainer

    Trainer(load_config(sys.argv[1]), ToyTask(), progress=False).fit()
