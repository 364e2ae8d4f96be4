"""What `olsd eval` runs per frame: `Prediction`, the `Predictor` protocol and every method's predictor.

Methods (`METHODS`): `olsd` (the completion pipeline), `scan` (the voxelized input: the "scan alone" baseline;
with point labels their per-voxel majority, without them occupancy only, as class IGNORE) and `lmscnet` (the
LMSCNet-style regression baseline, olsd_ros/lmscnet). Every predictor takes the same arguments; a given coarse
structure is used by the methods that can (olsd) and applied to all outputs by the harness.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
import torch

from olsd_ros.checkpoint import CheckpointError, load_model
from olsd_ros.config import resolve_device
from olsd_ros.errors import OlsdError
from olsd_ros.eval.settings import EvalSettings
from olsd_ros.grid import voxelize as vz
from olsd_ros.grid.clean import clean_points
from olsd_ros.lmscnet.config import LMSCNetConfig
from olsd_ros.lmscnet.model import STAGE as LMSCNET_STAGE
from olsd_ros.lmscnet.model import LMSCNet
from olsd_ros.models_dir import stage_dir
from olsd_ros.options import SamplingOptions
from olsd_ros.spec import SceneSpec, get_spec
from olsd_ros.taxonomy import IGNORE

METHODS = ("olsd", "scan", "lmscnet")


@dataclass
class Prediction:
    """grid uint8 [X, Y, Z] learning ids (255 = occupied, class unknown), per-stage timings in ms."""

    grid: np.ndarray
    timings_ms: dict[str, float]
    notes: list[str]


class Predictor(Protocol):
    spec: SceneSpec

    def predict(self, xyz: np.ndarray, labels: np.ndarray | None,
                structure: np.ndarray | None = None) -> Prediction:
        """xyz float [N, >=3] (sensor frame, m), labels uint8 [N] learning ids or None, structure bool
        [cx, cy, cz] a given coarse occupancy (used where the method can) -> Prediction."""
        ...


class OlsdPredictor:
    """The completion pipeline with the run's sampling options."""

    def __init__(self, s: EvalSettings) -> None:
        from olsd_ros.pipeline import CompletionPipeline

        self.pipeline = CompletionPipeline.from_pretrained(s.model, s.device)
        self.pipeline.conditioning(s.conditioning)  # OlsdError now if the models cannot do it
        self.spec, self.s = self.pipeline.spec, s

    def predict(self, xyz: np.ndarray, labels: np.ndarray | None, structure: np.ndarray | None = None) -> Prediction:
        s = self.s
        opts = SamplingOptions(s.structure_steps, s.latent_steps, s.mask_mode, seed=s.seed, num_samples=s.num_samples,
                               conditioning=s.conditioning, guidance=s.guidance, min_seen=s.min_seen)
        c = self.pipeline.complete(xyz, labels, opts, max_range=s.max_range, keep_observed=s.keep_observed,
                                   structure=structure, segment=s.segment, refine=s.refine)
        return Prediction(c.grid, c.timings_ms, c.notes)


class ScanBaseline:
    """The voxelized scan (within max_range) as the prediction."""

    def __init__(self, s: EvalSettings) -> None:
        self.spec, self.max_range = get_spec(s.preset), s.max_range

    def predict(self, xyz: np.ndarray, labels: np.ndarray | None,
                structure: np.ndarray | None = None) -> Prediction:
        t0 = time.perf_counter()
        clean = clean_points(xyz, self.max_range)
        if labels is None:
            grid = vz.occupancy(clean.xyz, self.spec).astype(np.uint8) * np.uint8(IGNORE)
        else:
            grid = vz.semantic_grid(clean.xyz, labels[clean.keep], self.spec)
        ms = (time.perf_counter() - t0) * 1e3
        return Prediction(grid, {"voxelize": ms, "total": ms}, clean.notes())


class LMSCNetPredictor:
    """A trained LMSCNet with its spec (the `lmscnet` method)."""

    def __init__(self, net: LMSCNet, config: LMSCNetConfig, spec_name: str, device: torch.device | str = "cpu",
                 max_range: float = 80.0) -> None:
        self.device = torch.device(device)
        self.net = net.to(self.device).eval().requires_grad_(False)
        self.config, self.spec, self.max_range = config, get_spec(spec_name), max_range
        if tuple(self.spec.grid) != config.grid or self.spec.num_classes != config.num_classes:
            raise CheckpointError(f"lmscnet model: grid {config.grid} / {config.num_classes} classes do not match "
                                  f"the {spec_name} spec")

    @classmethod
    def from_pretrained(cls, model_dir: str | Path, device: str = "cpu", max_range: float = 80.0) -> LMSCNetPredictor:
        """Load `model_dir` (config.yaml + model.safetensors from `olsd train lmscnet`, checksum-verified)."""
        if not Path(model_dir).is_dir():
            raise CheckpointError(f"{model_dir}: no such lmscnet model directory; train one with "
                                  "`olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti.yaml` "
                                  "(it writes OUT/model)")
        meta, state = load_model(model_dir, LMSCNET_STAGE)
        config = LMSCNetConfig.from_dict({k: v for k, v in meta["model"].items() if k != "class_weights"})
        net = config.build()
        net.load_state_dict(state)
        return cls(net, config, meta["spec"], resolve_device(device), max_range)

    def occupancy(self, xyz: np.ndarray) -> np.ndarray:
        """bool [X, Y, Z]: the voxelized finite points within max_range."""
        return vz.occupancy(clean_points(xyz, self.max_range).xyz, self.spec)

    @torch.inference_mode()
    def predict(self, xyz: np.ndarray, labels: np.ndarray | None = None,
                structure: np.ndarray | None = None) -> Prediction:
        """Prediction with grid uint8 [X, Y, Z] learning ids and voxelize / network / total timings (ms); labels
        and structure unused (the network takes geometry only)."""
        t0 = time.perf_counter()
        occupancy = torch.from_numpy(self.occupancy(xyz))[None].to(self.device)
        t1 = time.perf_counter()
        grid = self.net.labels(occupancy)[0].cpu().numpy()
        t2 = time.perf_counter()
        timings = {"voxelize": (t1 - t0) * 1e3, "network": (t2 - t1) * 1e3, "total": (t2 - t0) * 1e3}
        return Prediction(grid, timings, [])


def check_method(method: str) -> None:
    if method not in METHODS:
        raise OlsdError(f"unknown --method {method!r}; choose one of {METHODS}")


def make_predictor(s: EvalSettings) -> Predictor:
    """The predictor of `s.method`; OlsdError naming what is missing (e.g. --model)."""
    check_method(s.method)
    if s.method == "scan":
        return ScanBaseline(s)
    if s.model is None:
        raise OlsdError(f"--method {s.method} needs --model DIR (the pipeline folder, e.g. models/kitti, or the "
                        "stage folder)")
    if s.method == "lmscnet":
        return LMSCNetPredictor.from_pretrained(stage_dir(s.model, LMSCNET_STAGE), s.device, s.max_range)
    return OlsdPredictor(s)
