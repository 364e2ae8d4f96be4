"""Scene specs: the grid every stage works in, derived from one preset (DESIGN section 2).

Axis order is always (x, y, z) with x outermost and z fastest, as in SemanticKITTI files.
Lengths are metres, in the sensor frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olsd_ros.errors import SpecError
from olsd_ros.taxonomy import INDOOR, SEMANTIC_KITTI, Taxonomy

Shape3 = tuple[int, int, int]


@dataclass(frozen=True)
class SceneSpec:
    """One scene volume and its derived grids.

    grid: voxels per axis; voxel_size: edge in m; origin: min corner (m) in the sensor frame;
    patch: voxels per patch per axis; coarse: the structure (split) grid at octree depth 5.
    """

    name: str
    grid: Shape3
    voxel_size: float
    origin: tuple[float, float, float]
    patch: Shape3
    coarse: Shape3
    taxonomy: Taxonomy
    octree_depth: int = 6
    full_depth: int = 3

    def __post_init__(self) -> None:
        if any(g % p for g, p in zip(self.grid, self.patch, strict=True)):
            raise SpecError(f"{self.name}: grid {self.grid} not divisible by patch {self.patch}")
        if any(p % c for p, c in zip(self.patch_grid, self.coarse, strict=True)):
            raise SpecError(f"{self.name}: patch grid {self.patch_grid} not divisible by coarse {self.coarse}")

    @property
    def patch_grid(self) -> Shape3:
        """Patches per axis (64, 64, 32 for both presets)."""
        return tuple(g // p for g, p in zip(self.grid, self.patch, strict=True))  # type: ignore[return-value]

    @property
    def coarse_factor(self) -> Shape3:
        """Voxels per coarse cell per axis (8, 8, 2 outdoor)."""
        return tuple(g // c for g, c in zip(self.grid, self.coarse, strict=True))  # type: ignore[return-value]

    @property
    def extent(self) -> np.ndarray:
        """Volume size in metres, float64 [3]."""
        return np.asarray(self.grid, dtype=np.float64) * self.voxel_size

    @property
    def lower(self) -> np.ndarray:
        return np.asarray(self.origin, dtype=np.float64)

    @property
    def upper(self) -> np.ndarray:
        return self.lower + self.extent

    @property
    def num_classes(self) -> int:
        return self.taxonomy.num_classes

    def voxel_centers(self, index: np.ndarray) -> np.ndarray:
        """Centres (m, float32 [N, 3]) of integer voxel indices [N, 3]."""
        return (self.lower + (np.asarray(index, dtype=np.float64) + 0.5) * self.voxel_size).astype(np.float32)


KITTI = SceneSpec(
    name="kitti",
    grid=(256, 256, 32),
    voxel_size=0.2,
    origin=(0.0, -25.6, -2.0),
    patch=(4, 4, 1),
    coarse=(32, 32, 16),
    taxonomy=SEMANTIC_KITTI,
)

INDOOR_SENSOR_HEIGHT = 0.8  # m above the floor; the indoor volume starts at the floor
INDOOR_SPEC = SceneSpec(
    name="indoor",
    grid=(128, 128, 32),
    voxel_size=0.05,
    origin=(-3.2, -3.2, -INDOOR_SENSOR_HEIGHT),
    patch=(2, 2, 1),
    coarse=(32, 32, 16),
    taxonomy=INDOOR,
)

PRESETS: dict[str, SceneSpec] = {"kitti": KITTI, "indoor": INDOOR_SPEC}


def get_spec(name: str) -> SceneSpec:
    """The preset called `name`; SpecError listing the presets otherwise."""
    try:
        return PRESETS[name]
    except KeyError:
        raise SpecError(f"unknown scene preset {name!r}; choose one of {sorted(PRESETS)}") from None
