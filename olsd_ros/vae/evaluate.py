"""Reconstruction quality of a VAE: voxel accuracy, completion IoU / mIoU (official metric), split accuracy."""

from __future__ import annotations

import time
from collections.abc import Iterable

import numpy as np
import torch

from olsd_ros.eval.metrics import SSCConfusion
from olsd_ros.taxonomy import IGNORE
from olsd_ros.vae.model import DEPTH, GraphVAE


def _sync(device: torch.device) -> None:
    if device.type == "cuda":
        torch.cuda.synchronize(device)


@torch.no_grad()
def evaluate_reconstruction(model: GraphVAE, grids: Iterable[torch.Tensor], device: torch.device,
                            class_names: tuple[str, ...] | None = None) -> dict[str, float]:
    """Encode each batch [B, X, Y, Z] (posterior mean), decode on the true structure down to depth 5 with the
    finest level regrown from the split heads (as the pipeline does), and score against the input grid."""
    model.eval()
    conf = SSCConfusion(model.cfg.num_classes)
    correct = total = 0
    split_hits: dict[int, list[int]] = {}
    enc_ms, dec_ms, n = 0.0, 0.0, 0
    for grid in grids:
        grid = grid.to(device)
        _sync(device)
        t0 = time.perf_counter()
        posterior, graphs = model.encode(grid)
        _sync(device)
        t1 = time.perf_counter()
        decoded = model.decode(posterior.mean, graphs, known_depth=model.cfg.depth_stop)
        pred = model.to_grid(decoded, tuple(grid.shape))
        _sync(device)
        t2 = time.perf_counter()
        enc_ms, dec_ms, n = enc_ms + (t1 - t0) * 1e3, dec_ms + (t2 - t1) * 1e3, n + grid.shape[0]
        teacher = model.decode(posterior.mean, graphs, known_depth=DEPTH)
        for d, logits in teacher.split_logits.items():
            hits = split_hits.setdefault(d, [0, 0])
            hits[0] += int(((logits > 0) == graphs.octree.split[d]).sum())
            hits[1] += logits.numel()
        target, p = grid.cpu().numpy(), pred.cpu().numpy()
        occupied = (target > 0) & (target != IGNORE)
        correct += int((p[occupied] == target[occupied]).sum())
        total += int(occupied.sum())
        conf.add(p, target)
    scores = conf.scores(class_names)
    present = np.nonzero(conf.matrix.sum(axis=0)[1:])[0] + 1
    out = {"voxel_accuracy": correct / max(total, 1), "iou": scores["iou_completion"], "miou": scores["miou"],
           "miou_present_classes": float(conf.class_iou()[present].mean()) if present.size else 0.0,
           "precision": scores["precision"], "recall": scores["recall"],
           "encode_ms": enc_ms / max(n, 1), "decode_ms": dec_ms / max(n, 1)}
    out.update({f"split_accuracy_d{d}": h[0] / max(h[1], 1) for d, h in sorted(split_hits.items())})
    out.update({k: v for k, v in scores.items() if k.startswith("iou_")})
    return out

