"""Training throughput of a stage's config: seconds per step split into data, forward, backward + update, and
optionally the operators that take the time (torch.profiler). Nothing is written; the model starts from its
initialization or `init_from`, as `olsd train` would.

`olsd train STAGE --config C --throughput N [--profile K]` prints it; the figures of the shipped configs are in
docs/training_throughput.md.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass

import torch

from olsd_ros.train.trainer import Trainer


@dataclass(frozen=True)
class Throughput:
    """Median seconds per step of each part over the measured steps (after the warm-up ones), and their mean
    total (what a run's wall clock sees: slow steps, e.g. an epoch's first reads, included)."""

    steps: int
    data_s: float
    forward_s: float
    backward_s: float
    mean_step_s: float
    params: int
    trainable: int
    profile: str = ""

    @property
    def step_s(self) -> float:
        return self.data_s + self.forward_s + self.backward_s

    @property
    def steps_per_s(self) -> float:
        return 1.0 / self.step_s if self.step_s > 0 else float("inf")

    def lines(self) -> list[str]:
        return [f"steps measured: {self.steps} (median s per step)",
                f"data {self.data_s:.3f} s, forward {self.forward_s:.3f} s, backward + update {self.backward_s:.3f} s",
                f"step {self.step_s:.3f} s = {self.steps_per_s:.3f} steps/s (mean step {self.mean_step_s:.3f} s)",
                f"parameters {self.params:,} ({self.trainable:,} trained)"]


def _sync(device: torch.device) -> None:
    if device.type == "cuda":
        torch.cuda.synchronize(device)


def measure(trainer: Trainer, steps: int, warmup: int = 2, profile_rows: int = 0) -> Throughput:
    """Run `warmup` + `steps` training steps of `trainer` (its weights change; nothing is saved) and time them."""
    if steps < 1:
        raise ValueError(f"steps must be >= 1, got {steps}")
    batches = trainer.loader(trainer.train_set, 0, trainer.cfg.seed)
    sched = trainer.lr_schedule()
    parts: list[tuple[float, float, float]] = []

    def one_step() -> tuple[float, float, float]:
        t0 = time.perf_counter()
        batch = next(batches)
        t1 = time.perf_counter()
        loss, _ = trainer.forward(trainer.model, batch)
        _sync(trainer.device)
        t2 = time.perf_counter()
        trainer.backward_and_update(loss, sched)
        _sync(trainer.device)
        return t1 - t0, t2 - t1, time.perf_counter() - t2

    for _ in range(warmup):
        one_step()
    table = ""
    if profile_rows:
        with torch.profiler.profile(activities=[torch.profiler.ProfilerActivity.CPU]) as prof:
            parts = [one_step() for _ in range(steps)]
        table = prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=profile_rows)
    else:
        parts = [one_step() for _ in range(steps)]
    data, fwd, bwd = (statistics.median(p[i] for p in parts) for i in range(3))
    params = list(trainer.model.parameters())
    mean = statistics.fmean(sum(p) for p in parts)
    return Throughput(steps, data, fwd, bwd, mean, sum(p.numel() for p in params),
                      sum(p.numel() for p in params if p.requires_grad), table)
