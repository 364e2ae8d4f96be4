"""The training loop shared by every stage: AdamW, warmup + cosine LR, EMA, gradient clipping,
tqdm progress, periodic held-out evaluation, safetensors checkpoints, `--resume`, DDP.

A stage plugs in through a `Task`; the loop knows nothing of octrees or diffusion.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, Protocol

import torch
import yaml
from torch import nn
from torch.nn.parallel import DistributedDataParallel
from torch.utils.data import DataLoader, Dataset
from tqdm import tqdm

from olsd_ros.checkpoint import CheckpointError, git_revision, load_model, save_model, save_tensors
from olsd_ros.config import resolve_device
from olsd_ros.data.atomic import write_text
from olsd_ros.train.config import TrainConfig
from olsd_ros.train.distributed import DistInfo, all_reduce_mean, init_distributed, shutdown
from olsd_ros.train.ema import EMA
from olsd_ros.train.sampler import VirtualIndexSampler

STATE_DIR = "train_state"


class Task(Protocol):
    """What a stage provides to the trainer."""

    def build_model(self) -> nn.Module: ...
    def datasets(self) -> tuple[Dataset, Dataset]: ...
    def collate(self, items: list[Any]) -> Any: ...
    def loss(self, model: nn.Module, batch: Any, device: torch.device) -> tuple[torch.Tensor, dict[str, float]]: ...
    def evaluate(self, model: nn.Module, batches: Iterator[Any], device: torch.device) -> dict[str, float]: ...
    def model_config(self) -> dict[str, Any]: ...


def seed_everything(seed: int) -> None:
    """Seed torch's global generator (model init, noise, dropout); data augmentation is seeded per item."""
    torch.manual_seed(seed)


def _single_thread_worker(_: int) -> None:
    """Data workers decode files; one thread each keeps them from oversubscribing the cores."""
    torch.set_num_threads(1)


def lr_factor(step: int, warmup: int, total: int) -> float:
    """Linear warmup, then cosine decay to 10% of the peak."""
    if step < warmup:
        return (step + 1) / warmup
    progress = min(1.0, (step - warmup) / max(1, total - warmup))
    return 0.1 + 0.9 * 0.5 * (1.0 + math.cos(math.pi * progress))


def _flatten_optimizer(opt: torch.optim.Optimizer) -> tuple[dict[str, torch.Tensor], list[dict]]:
    sd = opt.state_dict()
    tensors = {f"opt.{pid}.{key}": (v if torch.is_tensor(v) else torch.tensor(v))
               for pid, st in sd["state"].items() for key, v in st.items()}
    return tensors, sd["param_groups"]


def _unflatten_optimizer(tensors: dict[str, torch.Tensor], groups: list[dict]) -> dict:
    state: dict[int, dict[str, torch.Tensor]] = {}
    for name, v in tensors.items():
        if name.startswith("opt."):
            _, pid, key = name.split(".", 2)
            state.setdefault(int(pid), {})[key] = v
    return {"state": state, "param_groups": groups}


class Trainer:
    """Runs `cfg.train.steps` optimisation steps of `task`, writing into `cfg.out`:
    `train_state/` (resumable), `model/` (EMA weights + config.yaml), `metrics.jsonl`."""

    def __init__(self, cfg: TrainConfig, task: Task, progress: bool = True) -> None:
        self.cfg, self.task = cfg, task
        if cfg.threads > 0:
            torch.set_num_threads(cfg.threads)
        self.device = resolve_device(cfg.device)
        self.dist: DistInfo = init_distributed(self.device)
        if self.device.type == "cuda" and self.dist.enabled:
            self.device = torch.device("cuda", self.dist.local_rank)
        self.out = Path(cfg.out)
        self.progress = progress and self.dist.is_main
        seed_everything(cfg.seed + self.dist.rank)
        self.model = task.build_model().to(self.device)
        self.ema = EMA(self.model, cfg.train.ema_decay)
        self.opt = torch.optim.AdamW(self.model.parameters(), lr=cfg.train.lr, betas=cfg.train.betas,
                                     weight_decay=cfg.train.weight_decay)
        self.step = 0
        self.wall = 0.0
        self.init_from: dict[str, Any] | None = None
        self.train_set, self.val_set = task.datasets()

    # ---- state -------------------------------------------------------------------------------
    def save_state(self) -> None:
        if not self.dist.is_main:
            return
        opt_tensors, groups = _flatten_optimizer(self.opt)
        tensors = {f"model.{k}": v for k, v in self.model.state_dict().items()}
        tensors.update({f"ema.{k}": v for k, v in self.ema.shadow.state_dict().items()})
        tensors.update(opt_tensors)
        tensors["rng.torch"] = torch.get_rng_state()
        save_tensors(self.out / STATE_DIR / "state.safetensors", tensors)
        groups = json.loads(json.dumps(groups))  # tuples -> lists, for YAML
        meta = {"step": self.step, "wall_s": self.wall, "param_groups": groups, "config": self.cfg.to_dict(),
                "init_from": self.init_from}
        write_text(self.out / STATE_DIR / "state.yaml", yaml.safe_dump(meta, sort_keys=False))

    def load_state(self) -> bool:
        """Resume from `out/train_state` if present; True when resumed."""
        from safetensors.torch import load_file

        meta_path = self.out / STATE_DIR / "state.yaml"
        if not meta_path.is_file():
            return False
        meta = yaml.safe_load(meta_path.read_text())
        tensors = load_file(str(self.out / STATE_DIR / "state.safetensors"))

        def part(prefix: str) -> dict[str, torch.Tensor]:
            return {k[len(prefix):]: v for k, v in tensors.items() if k.startswith(prefix)}

        self.model.load_state_dict(part("model."))
        self.ema.shadow.load_state_dict(part("ema."))
        self.opt.load_state_dict(_unflatten_optimizer(tensors, meta["param_groups"]))
        torch.set_rng_state(tensors["rng.torch"])
        self.step, self.wall = int(meta["step"]), float(meta["wall_s"])
        self.init_from = meta.get("init_from")
        return True

    def load_init(self, stage_dir: str | Path) -> None:
        """Start from the weights of a trained stage directory (same stage, spec and sizes, but for the model's
        `optional_keys`, which keep their start; fresh optimizer and LR schedule); its provenance is kept under
        `provenance.init_from` of the exported model."""
        config, state = load_model(stage_dir, self.cfg.stage, self.cfg.spec)
        optional = set(getattr(self.model, "optional_keys", ()))  # parts a model may grow, e.g. a head's inputs
        resized = self._resized_keys(state)
        state = {k: v for k, v in state.items() if k not in resized}
        optional |= set(resized)
        try:
            missing, unexpected = self.model.load_state_dict(state, strict=False)
            if unexpected or set(missing) - optional:
                raise RuntimeError(f"missing keys {sorted(set(missing) - optional)}, unexpected keys {unexpected}")
        except RuntimeError as exc:
            detail = " ".join(str(exc).split())[:300]
            raise CheckpointError(f"--init-from {stage_dir}: its weights do not fit the model of this config "
                                  f"({detail}); use a model trained with the same sizes") from None
        self.ema.shadow.load_state_dict(self.model.state_dict())
        prov = config.get("provenance", {}) or {}
        self.init_from = {"dir": str(stage_dir), "sha256": config["weights"]["sha256"],
                          "steps": prov.get("steps"), "wall_time_s": prov.get("wall_time_s"),
                          "data": prov.get("data"), "init_from": prov.get("init_from")}
        if resized:
            self.init_from["fresh"] = resized

    def _resized_keys(self, state: dict[str, torch.Tensor]) -> list[str]:
        """Keys of `state` under the model's `resizable_keys` prefixes (parts a config may resize, e.g. a VAE's
        decoder) whose shape differs from the model's: they keep their fresh initialization."""
        prefixes = tuple(getattr(self.model, "resizable_keys", ()))
        own = self.model.state_dict()
        return sorted(k for k, v in state.items()
                      if prefixes and k.startswith(prefixes) and k in own and own[k].shape != v.shape)

    def export(self) -> Path:
        """Write the inference model (EMA weights) with its provenance to `out/model`."""
        cfg = self.cfg
        config = {
            "stage": cfg.stage,
            "spec": cfg.spec,
            "model": self.task.model_config(),
            "provenance": {
                "steps": self.step, "seed": cfg.seed, "wall_time_s": round(self.wall, 1),
                "world_size": self.dist.world_size, "device": self.device.type, "data": cfg.data,
                "train": cfg.to_dict()["train"], "git_revision": git_revision(),
                "torch": str(torch.__version__), "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            },
        }
        if self.init_from is not None:
            config["provenance"]["init_from"] = self.init_from
        return save_model(self.out / "model", self.ema.shadow.state_dict(), config)

    # ---- loop ----------------------------------------------------------------------------------
    def forward(self, model: nn.Module, batch: Any) -> tuple[torch.Tensor, dict[str, float]]:
        """The task's loss of one batch, in training mode."""
        model.train()
        return self.task.loss(model, batch, self.device)

    def backward_and_update(self, loss: torch.Tensor, sched: torch.optim.lr_scheduler.LRScheduler) -> torch.Tensor:
        """Backward, gradient clipping, optimizer and LR steps, EMA update; returns the gradient norm."""
        self.opt.zero_grad(set_to_none=True)
        loss.backward()
        grad_norm = torch.nn.utils.clip_grad_norm_(self.model.parameters(), self.cfg.train.grad_clip)
        self.opt.step()
        sched.step()
        self.ema.update(self.model)
        return grad_norm

    def lr_schedule(self) -> torch.optim.lr_scheduler.LambdaLR:
        """Warmup + cosine over `train.steps`, positioned at the current step."""
        tcfg = self.cfg.train
        return torch.optim.lr_scheduler.LambdaLR(
            self.opt, lambda s: lr_factor(s, tcfg.warmup_steps, tcfg.steps), last_epoch=self.step - 1)

    def loader(self, dataset: Dataset, start: int, seed: int, shard: bool = True) -> Iterator[Any]:
        rank, world = (self.dist.rank, self.dist.world_size) if shard else (0, 1)
        sampler = VirtualIndexSampler(len(dataset), seed, rank, world, start)
        workers = self.cfg.train.num_workers
        loader = DataLoader(dataset, batch_size=self.cfg.train.batch_size, sampler=sampler, num_workers=workers,
                            collate_fn=self.task.collate, persistent_workers=workers > 0,
                            generator=torch.Generator().manual_seed(seed),  # keeps the global RNG untouched
                            worker_init_fn=_single_thread_worker)
        return iter(loader)

    def evaluate(self) -> dict[str, float]:
        batches = self.loader(self.val_set, 0, self.cfg.seed + 7, shard=False)
        n = min(self.cfg.train.eval_batches, max(1, len(self.val_set) // self.cfg.train.batch_size))
        with torch.no_grad():
            metrics = self.task.evaluate(self.ema.shadow, (next(batches) for _ in range(n)), self.device)
        return metrics

    def _log(self, record: dict[str, Any]) -> None:
        if self.dist.is_main:
            with open(self.out / "metrics.jsonl", "a") as f:
                f.write(json.dumps(record) + "\n")

    def _drop_log_after(self, step: int) -> None:
        """Drop the records of steps after `step` (the run that was cut off logged past its last checkpoint;
        the resumed run logs them again)."""
        path = self.out / "metrics.jsonl"
        if not (self.dist.is_main and path.is_file()):
            return
        lines = path.read_text().splitlines()
        kept = [line for line in lines if line.strip() and json.loads(line).get("step", 0) <= step]
        if len(kept) < len(lines):
            write_text(path, "".join(line + "\n" for line in kept))

    def _out_of_time(self) -> bool:
        limit = self.cfg.train.max_wall_s
        return limit is not None and self.wall >= limit

    def _stop_early(self) -> None:
        """`train.max_wall_s` reached before `train.steps`: log a held-out evaluation of the weights exported."""
        metrics = {"step": self.step, "stopped_at_wall_s": round(self.wall, 1),
                   **{f"val/{k}": v for k, v in self.evaluate().items()}}
        self._log(metrics)
        if self.progress:
            tqdm.write(f"train.max_wall_s = {self.cfg.train.max_wall_s} s reached at step {self.step}: "
                       + json.dumps(metrics))

    def fit(self, resume: bool = False, on_eval: Callable[[dict[str, Any]], None] | None = None,
            init_from: str | Path | None = None) -> Path:
        """Train to `train.steps`; `resume` continues `out/train_state`, else `init_from` (a trained stage dir)
        gives the starting weights."""
        cfg, tcfg = self.cfg, self.cfg.train
        self.out.mkdir(parents=True, exist_ok=True)
        resumed = resume and self.load_state()
        if resume and not resumed and self.dist.is_main:
            print(f"--resume: no state in {self.out / STATE_DIR}, starting from step 0")
        if resumed:
            self._drop_log_after(self.step)
        if init_from is not None and not resumed:
            self.load_init(init_from)
        model: nn.Module = self.model
        if self.dist.enabled:
            model = DistributedDataParallel(self.model, find_unused_parameters=True)
        sched = self.lr_schedule()
        batches = self.loader(self.train_set, self.step * tcfg.batch_size, cfg.seed)
        bar = tqdm(total=tcfg.steps, initial=self.step, desc=f"train {cfg.stage}", disable=not self.progress,
                   dynamic_ncols=True)
        try:
            while self.step < tcfg.steps and not self._out_of_time():
                t0 = time.perf_counter()
                loss, logs = self.forward(model, next(batches))
                grad_norm = self.backward_and_update(loss, sched)
                self.step += 1
                self.wall += time.perf_counter() - t0
                bar.update(1)
                if self.step % tcfg.log_every == 0 or self.step == tcfg.steps:
                    logs = all_reduce_mean({"loss": loss.item(), **logs}, self.dist)
                    bar.set_postfix({k: f"{v:.4g}" for k, v in logs.items()})
                    self._log({"step": self.step, "lr": sched.get_last_lr()[0], "grad_norm": float(grad_norm),
                               **logs})
                if self.step % tcfg.eval_every == 0 or self.step == tcfg.steps:
                    metrics = {"step": self.step, **{f"val/{k}": v for k, v in self.evaluate().items()}}
                    self._log(metrics)
                    if self.progress:
                        tqdm.write(json.dumps(metrics))
                    if on_eval:
                        on_eval(metrics)
                if self.step % tcfg.ckpt_every == 0 or self.step == tcfg.steps or self._out_of_time():
                    self.save_state()
            if self._out_of_time() and self.step < tcfg.steps:
                self._stop_early()
            return self.export() if self.dist.is_main else self.out / "model"
        finally:
            bar.close()
            shutdown(self.dist)
