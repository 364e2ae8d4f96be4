"""Property tests of the voxelizer against a point-by-point reference: floor((p - origin) / voxel) inside the
grid, non-finite points dropped; hostile inputs raise DataFormatError and nothing else.

Statistics: `pytest test/test_voxelize_properties.py --hypothesis-show-statistics`.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from olsd_ros.errors import DataFormatError
from olsd_ros.grid import voxelize as vz
from olsd_ros.spec import INDOOR_SPEC, KITTI, SceneSpec
from olsd_ros.taxonomy import IGNORE

PROPERTY = settings(max_examples=150, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow])
SPECS = {"kitti": KITTI, "indoor": INDOOR_SPEC}
SPECIALS = (math.nan, -math.nan, math.inf, -math.inf, 1e308, -1e308, 1e20, -1e20, 2.0**63, 5e-324, -0.0)
FLOAT_DTYPES = ("float64", "float32", "float16")
INT_DTYPES = ("int64", "int32", "int16", "uint8")


# ---- the reference ---------------------------------------------------------------------------

def reference_index(point: list[float], spec: SceneSpec, version: str) -> tuple[int, int, int] | None:
    """The voxel of one point (x, y, z floats), or None where it is non-finite or outside the grid."""
    q = [(v - o) / spec.voxel_size for v, o in zip(point, spec.origin, strict=True)]
    if not all(math.isfinite(v) for v in q):
        return None
    idx = [math.floor(v) for v in q]
    if not all(0 <= i < g for i, g in zip(idx, spec.grid, strict=True)):
        return None
    if version == "1.0":
        idx[2] += 1
        if idx[2] >= spec.grid[2]:
            return None
    return tuple(idx)


def reference_indices(points: np.ndarray, spec: SceneSpec, version: str) -> list[tuple[int, int, int] | None]:
    return [reference_index([float(v) for v in row[:3]], spec, version) for row in points]


def reference_semantics(indices: list, labels: np.ndarray) -> dict[tuple[int, int, int], int]:
    """{voxel: learning id}: majority of the labels > 0 (ties: smaller id), IGNORE where only 0 voted."""
    votes: dict[tuple[int, int, int], Counter] = {}
    for idx, label in zip(indices, labels.tolist(), strict=True):
        if idx is not None:
            votes.setdefault(idx, Counter())[label] += 1
    out = {}
    for idx, counter in votes.items():
        counter.pop(0, None)
        out[idx] = min(counter, key=lambda c: (-counter[c], c)) if counter else IGNORE
    return out


# ---- strategies ------------------------------------------------------------------------------

def coordinate(lo: float, size: float, cells: int) -> st.SearchStrategy[float]:
    """Inside/around one axis of the volume, exactly on voxel boundaries, or non-finite / huge."""
    return st.one_of(st.floats(lo - 2 * size, lo + (cells + 2) * size, allow_nan=False),
                     st.integers(-2, cells + 2).map(lambda k: lo + k * size), st.sampled_from(SPECIALS))


@st.composite
def point_sets(draw: st.DrawFn, spec: SceneSpec) -> np.ndarray:
    """[N, 3..5] points (N 0..60) of a random float or integer dtype."""
    n, columns = draw(st.integers(0, 60)), draw(st.integers(3, 5))
    dtype = draw(st.sampled_from(FLOAT_DTYPES + INT_DTYPES))
    if dtype in INT_DTYPES:
        info = np.iinfo(dtype)
        values = st.one_of(st.integers(max(-3, int(info.min)), 60), st.integers(int(info.min), int(info.max)))
        rows = [[draw(values) for _ in range(columns)] for _ in range(n)]
        return np.array(rows, dtype=dtype).reshape(n, columns)
    axes = [coordinate(lo, spec.voxel_size, cells) for lo, cells in zip(spec.origin, spec.grid, strict=True)]
    rows = [[draw(a) for a in axes] + [draw(st.floats())] * (columns - 3) for _ in range(n)]
    with np.errstate(over="ignore"):
        return np.array(rows, dtype=np.float64).reshape(n, columns).astype(dtype)


def describe(points: np.ndarray, indices: list) -> None:
    event(f"dtype: {points.dtype}")
    finite = np.isfinite(points[:, :3].astype(np.float64)).all(axis=1)
    event("points: none" if not len(points) else f"points: {'some' if (~finite).any() else 'no'} non-finite")
    event(f"inside the grid: {'none' if all(i is None for i in indices) else 'some'}")


# ---- properties ------------------------------------------------------------------------------

@pytest.mark.parametrize("spec_name", sorted(SPECS))
@pytest.mark.parametrize("version", vz.VOXEL_VERSIONS)
@PROPERTY
@given(data=st.data())
def test_occupancy_and_keep_mask_equal_the_reference(spec_name, version, data):
    spec = SPECS[spec_name]
    points = data.draw(point_sets(spec))
    expected = reference_indices(points, spec, version)
    describe(points, expected)
    idx, keep = vz.voxel_indices(points, spec, version)
    assert keep.tolist() == [i is not None for i in expected]
    assert [tuple(i) for i in idx.tolist()] == [i for i in expected if i is not None]
    occ = vz.occupancy(points, spec, version)
    assert occ.shape == spec.grid and occ.dtype == bool
    assert {tuple(i) for i in np.argwhere(occ).tolist()} == {i for i in expected if i is not None}


@pytest.mark.parametrize("version", vz.VOXEL_VERSIONS)
@PROPERTY
@given(data=st.data())
def test_semantic_grid_equals_the_majority_reference(version, data):
    points = data.draw(point_sets(KITTI))
    labels = np.array(data.draw(st.lists(st.sampled_from((0, 1, 2, 9, 19, IGNORE)), min_size=len(points),
                                         max_size=len(points))), dtype=data.draw(st.sampled_from(("uint8", "int64"))))
    expected = reference_semantics(reference_indices(points, KITTI, version), labels)
    event(f"voxels: {'none' if not expected else 'some'}, IGNORE voxels: {IGNORE in expected.values()}")
    grid = vz.semantic_grid(points, labels, KITTI, version)
    assert {tuple(i): int(grid[tuple(i)]) for i in np.argwhere(grid).tolist()} == expected


HOSTILE_POINTS = {
    "1-D": np.zeros(6), "[N, 2]": np.zeros((4, 2)), "[N, 3, 1]": np.zeros((4, 3, 1)), "scalar": 3.0,
    "ragged list": [[1.0, 2.0, 3.0], [1.0]], "strings": np.array([["1", "2", "3"]]), "objects": np.array([[None] * 3]),
    "complex": np.zeros((2, 3), complex), "bool": np.ones((2, 3), bool), "None": None, "dict": {"x": 1},
}
HOSTILE_LABELS = {
    "too short": np.zeros(2, np.uint8), "2-D": np.zeros((3, 1), np.uint8), "float": np.zeros(3),
    "negative": np.array([0, -1, 2]), "above 255": np.array([0, 256, 2]), "bool": np.ones(3, bool),
}


@pytest.mark.parametrize("case", sorted(HOSTILE_POINTS))
def test_hostile_points_raise_data_format_error(case):
    with pytest.raises(DataFormatError, match=r"^points: (expected \[N, >=3\]|not a rectangular|x, y, z must be)"):
        vz.occupancy(HOSTILE_POINTS[case], KITTI)


@pytest.mark.parametrize("case", sorted(HOSTILE_LABELS))
def test_hostile_labels_raise_data_format_error(case):
    points = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
    with pytest.raises(DataFormatError, match=r"^labels: (expected \[3\]|learning ids must be)"):
        vz.semantic_grid(points, HOSTILE_LABELS[case], KITTI)


def test_label_range_is_0_to_255_so_no_label_spills_into_the_next_voxel():
    points = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert vz.semantic_grid(points, np.array([255, 255]), KITTI)[5, 128, 10] == IGNORE
    with pytest.raises(DataFormatError, match=r"learning ids must be in 0\.\.255, got 0\.\.256"):
        vz.semantic_grid(points, np.array([0, 256]), KITTI)


def test_unknown_voxel_version_is_named():
    with pytest.raises(DataFormatError, match=r"voxel_version must be one of \('1.0', '1.1'\), got '2'"):
        vz.occupancy(np.zeros((1, 3)), KITTI, "2")
