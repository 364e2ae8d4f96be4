import numpy as np
import pytest

from olsd_ros.errors import DataFormatError, SpecError
from olsd_ros.spec import INDOOR_SPEC, KITTI, get_spec
from olsd_ros.taxonomy import IGNORE, INDOOR, KITTI_LEARNING_MAP, KITTI_RAW_NAMES, SEMANTIC_KITTI


def test_kitti_spec_numbers():
    assert KITTI.grid == (256, 256, 32) and KITTI.patch_grid == (64, 64, 32)
    assert KITTI.coarse == (32, 32, 16) and KITTI.coarse_factor == (8, 8, 2)
    np.testing.assert_allclose(KITTI.upper, [51.2, 25.6, 4.4])
    assert INDOOR_SPEC.patch_grid == (64, 64, 32) and INDOOR_SPEC.coarse_factor == (4, 4, 2)
    np.testing.assert_allclose(INDOOR_SPEC.extent, [6.4, 6.4, 1.6])


def test_unknown_preset_lists_choices():
    with pytest.raises(SpecError, match="indoor"):
        get_spec("outdoor")


def test_kitti_taxonomy_matches_official_tables():
    assert SEMANTIC_KITTI.num_classes == 20
    assert SEMANTIC_KITTI.class_names[1] == "car" and SEMANTIC_KITTI.class_names[19] == "traffic-sign"
    assert set(KITTI_LEARNING_MAP) == set(KITTI_RAW_NAMES)
    raw = np.array(sorted(KITTI_LEARNING_MAP))
    learn = SEMANTIC_KITTI.to_learning(raw)
    assert learn.tolist() == [KITTI_LEARNING_MAP[r] for r in raw]
    assert SEMANTIC_KITTI.to_learning(np.array([252, 60, 99, 1])).tolist() == [1, 9, 0, 0]
    # inverse map is a right inverse of the learning map
    ids = np.arange(20)
    assert (SEMANTIC_KITTI.to_learning(SEMANTIC_KITTI.to_raw(ids)) == ids).all()
    # colours are RGB: car is (100, 150, 245) = BGR (245, 150, 100) in the yaml
    assert SEMANTIC_KITTI.colors[1].tolist() == [100, 150, 245]


def test_instance_bits_ignored_and_unknown_ids_named():
    assert SEMANTIC_KITTI.to_learning(np.array([(7 << 16) | 10], dtype=np.uint32)).tolist() == [1]
    with pytest.raises(DataFormatError, match=r"\[12\]"):
        SEMANTIC_KITTI.to_learning(np.array([10, 12]), "x.label")
    with pytest.raises(DataFormatError):
        SEMANTIC_KITTI.to_raw(np.array([20]))
    assert SEMANTIC_KITTI.to_raw(np.array([IGNORE])).tolist() == [0]


def test_indoor_taxonomy():
    assert INDOOR.class_names[0] == "empty" and "chair" in INDOOR.class_names
    assert INDOOR.colors.shape == (INDOOR.num_classes, 3)
    assert len({tuple(c) for c in INDOOR.colors}) == INDOOR.num_classes
