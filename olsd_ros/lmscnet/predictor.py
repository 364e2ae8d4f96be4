"""Inference with a trained LMSCNet baseline: points (sensor frame, m) -> uint8 learning-id grid of its spec."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import torch

from olsd_ros.eval.harness import Prediction
from olsd_ros.grid import voxelize as vz
from olsd_ros.grid.clean import clean_points
from olsd_ros.lmscnet.config import LMSCNetConfig
from olsd_ros.lmscnet.model import LMSCNet, predict_labels
from olsd_ros.spec import get_spec
from olsd_ros.train.checkpoint import CheckpointError, load_model
from olsd_ros.train.config import resolve_device

STAGE = "lmscnet"


class LMSCNetPredictor:
    """A trained LMSCNet with its spec; `predict` follows the harness's Predictor protocol (labels unused)."""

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
        meta, state = load_model(model_dir, STAGE)
        config = LMSCNetConfig.from_dict({k: v for k, v in meta["model"].items() if k != "class_weights"})
        net = config.build()
        net.load_state_dict(state)
        return cls(net, config, meta["spec"], resolve_device(device), max_range)

    def occupancy(self, xyz: np.ndarray) -> np.ndarray:
        """bool [X, Y, Z]: the voxelized finite points within max_range."""
        return vz.occupancy(clean_points(xyz, self.max_range).xyz, self.spec)

    @torch.inference_mode()
    def predict(self, xyz: np.ndarray, labels: np.ndarray | None = None) -> Prediction:
        """Prediction with grid uint8 [X, Y, Z] learning ids and voxelize / network / total timings (ms)."""
        t0 = time.perf_counter()
        occupancy = torch.from_numpy(self.occupancy(xyz))[None].to(self.device)
        t1 = time.perf_counter()
        grid = predict_labels(self.net(occupancy))[0].cpu().numpy()
        t2 = time.perf_counter()
        timings = {"voxelize": (t1 - t0) * 1e3, "network": (t2 - t1) * 1e3, "total": (t2 - t0) * 1e3}
        return Prediction(grid, timings, [])
