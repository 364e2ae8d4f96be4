"""The official SemanticKITTI scene-completion metric (semantic-kitti-api `evaluate_completion.py`).

A confusion matrix (rows = prediction, columns = ground truth) over the voxels whose target is
not 255 and not `.invalid`; completion IoU = TP of "occupied vs empty" over all but the
empty/empty cell; mIoU = mean IoU of classes 1..C-1 (a class absent from both counts as 0, as
officially). Raw ids are mapped with learning_map, except that raw ids mapping to 0 other than
raw 0 itself become 255 ("invalid"), since in voxel files 0 means empty, not unlabeled.
"""

from __future__ import annotations

import numpy as np

from olsd_ros.errors import DataFormatError
from olsd_ros.taxonomy import IGNORE, Taxonomy

EPS = np.finfo(np.float32).eps


def raw_to_eval(raw: np.ndarray, taxonomy: Taxonomy) -> np.ndarray:
    """Raw voxel ids -> eval ids (uint8): learning ids, with non-empty raw ids of class 0 -> 255."""
    raw = np.asarray(raw)
    learn = taxonomy.to_learning(raw)
    return np.where((learn == 0) & (raw != 0), IGNORE, learn).astype(np.uint8)


class SSCConfusion:
    """Accumulates the official confusion matrix over frames."""

    def __init__(self, num_classes: int) -> None:
        self.num_classes = num_classes
        self.matrix = np.zeros((num_classes, num_classes), dtype=np.int64)

    def add(self, pred: np.ndarray, target: np.ndarray, invalid: np.ndarray | None = None) -> None:
        """pred, target: learning/eval ids of the same shape; voxels with target 255 or invalid are skipped."""
        pred, target = np.asarray(pred), np.asarray(target)
        if pred.shape != target.shape:
            raise DataFormatError(f"prediction shape {pred.shape} differs from ground truth {target.shape}")
        mask = target != IGNORE
        if invalid is not None:
            mask &= ~np.asarray(invalid, dtype=bool)
        p, t = pred[mask].astype(np.int64), target[mask].astype(np.int64)
        if p.size and p.max() >= self.num_classes:
            raise DataFormatError(f"prediction holds ids >= {self.num_classes} on evaluated voxels")
        self.matrix += np.bincount(p * self.num_classes + t, minlength=self.num_classes**2).reshape(
            self.num_classes, self.num_classes)

    def class_iou(self) -> np.ndarray:
        tp = np.diag(self.matrix).astype(np.float64)
        fp = self.matrix.sum(axis=1) - tp
        fn = self.matrix.sum(axis=0) - tp
        return tp / (tp + fp + fn + 1e-15)

    def scores(self, class_names: tuple[str, ...] | None = None) -> dict[str, float]:
        """iou_completion, miou, precision, recall, and iou_<class> for classes 1..C-1."""
        conf = self.matrix
        occupied_tp = conf[1:, 1:].sum()
        iou = self.class_iou()
        out = {
            "iou_completion": float(occupied_tp / max(conf.sum() - conf[0, 0], 1)),
            "miou": float(iou[1:].mean()),
            "precision": float(occupied_tp / (conf[1:, :].sum() + EPS)),
            "recall": float(occupied_tp / (conf[:, 1:].sum() + EPS)),
        }
        names = class_names or tuple(str(i) for i in range(self.num_classes))
        out.update({f"iou_{names[i]}": float(iou[i]) for i in range(1, self.num_classes)})
        return out
