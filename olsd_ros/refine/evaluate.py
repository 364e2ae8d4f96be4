"""A trained refinement head scored on the frames of a refinement cache at a range of thresholds
(`olsd refine eval`): the official IoU / mIoU of the refined grids (observation applied) next to those of the
input completions, so the threshold a head ships with is chosen on validation frames, and reproducibly."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import torch
from tqdm import tqdm

from olsd_ros.eval.metrics import SSCConfusion
from olsd_ros.refine.dataset import RefinePairs
from olsd_ros.refine.model import RefineHead, observed

SCORES = ("iou_completion", "miou", "precision", "recall")


@torch.no_grad()
def threshold_scores(head: RefineHead, upstream: dict[str, str], cache: str | Path, sequences: list[str],
                     thresholds: Sequence[float], device: torch.device | str = "cpu",
                     progress: bool = True, mirror: bool = False) -> dict[float | None, dict[str, float]]:
    """threshold -> SCORES of the head's refinement of every cached frame of `sequences` (whole scenes), and
    None -> the SCORES of the input completions; `mirror`: the head's probabilities averaged with those of the
    mirror image (RefineHead.candidate_probabilities); RefineCacheError when the cache is not of `upstream`."""
    head = head.to(device).eval()
    frames = RefinePairs(cache, sequences, upstream, augment=False, evidence=bool(head.evidence))
    refined = {t: SSCConfusion(head.num_classes) for t in thresholds}
    given = SSCConfusion(head.num_classes)
    for i in tqdm(range(len(frames)), desc="refine eval", disable=not progress, dynamic_ncols=True):
        completion, visibility, target, _, *evidence = (a[None].to(device) for a in frames[i])
        e = evidence[0] if evidence else None
        voxels, probs = head.candidate_probabilities(completion, visibility, e, mirror)
        truth = target.cpu().numpy()
        for t, confusion in refined.items():
            grid = observed(head.decide(completion, visibility, voxels, probs, t), completion, visibility)
            confusion.add(grid.cpu().numpy(), truth)
        given.add(completion.cpu().numpy(), truth)
    out: dict[float | None, dict[str, float]] = {None: _pick(given)}
    out.update({t: _pick(c) for t, c in refined.items()})
    return out


def _pick(confusion: SSCConfusion) -> dict[str, float]:
    scores = confusion.scores()
    return {k: scores[k] for k in SCORES}
