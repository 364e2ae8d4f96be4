import numpy as np

from olsd_ros.eval.metrics import SSCConfusion, raw_to_eval
from olsd_ros.taxonomy import SEMANTIC_KITTI


def reference_scores(pred: np.ndarray, target: np.ndarray, invalid: np.ndarray, n: int) -> tuple[float, float]:
    """Slow, literal re-statement of the official evaluation for one frame."""
    conf = np.zeros((n, n), dtype=np.int64)
    for p, t, bad in zip(pred.ravel(), target.ravel(), invalid.ravel(), strict=True):
        if t != 255 and not bad:
            conf[p, t] += 1
    tp = np.diag(conf)
    iou = tp / (tp + (conf.sum(1) - tp) + (conf.sum(0) - tp) + 1e-15)
    return conf[1:, 1:].sum() / (conf.sum() - conf[0, 0]), iou[1:].mean()


def test_matches_literal_reference():
    rng = np.random.default_rng(0)
    target = rng.choice([0, 0, 0, 1, 9, 13, 15, 255], size=(20, 20, 8)).astype(np.uint8)
    pred = np.where(rng.random(target.shape) < 0.7, np.where(target == 255, 0, target),
                    rng.integers(0, 20, target.shape)).astype(np.uint8)
    invalid = rng.random(target.shape) < 0.1
    conf = SSCConfusion(20)
    conf.add(pred, target, invalid)
    scores = conf.scores(SEMANTIC_KITTI.class_names)
    iou_c, miou = reference_scores(pred, target, invalid, 20)
    assert np.isclose(scores["iou_completion"], iou_c) and np.isclose(scores["miou"], miou)
    assert 0.3 < scores["iou_completion"] < 0.95
    assert scores["iou_car"] > 0 and scores["iou_bicycle"] == 0.0  # absent classes count as 0


def test_perfect_and_empty_prediction():
    target = np.zeros((8, 8, 4), dtype=np.uint8)
    target[2:4, 2:4, :2] = 9
    conf = SSCConfusion(20)
    conf.add(target, target)
    assert conf.scores()["iou_completion"] == 1.0 and np.isclose(conf.scores()["iou_9"], 1.0)
    empty = SSCConfusion(20)
    empty.add(np.zeros_like(target), target)
    assert empty.scores()["iou_completion"] == 0.0 and empty.scores()["miou"] == 0.0


def test_raw_remap_marks_unlabeled_structure_invalid():
    raw = np.array([0, 10, 52, 99, 1, 40, 252])
    assert raw_to_eval(raw, SEMANTIC_KITTI).tolist() == [0, 1, 255, 255, 255, 9, 1]
