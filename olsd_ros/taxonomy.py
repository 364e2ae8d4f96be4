"""Semantic taxonomies: class names, colours and the raw-id <-> learning-id maps.

The SemanticKITTI tables are those of semantic-kitti-api `config/semantic-kitti.yaml`
(colours there are BGR; `Taxonomy.colors` is RGB). Learning id 0 is "empty/unlabeled",
255 is "ignore" in voxel grids.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from olsd_ros.errors import DataFormatError

IGNORE = 255

# raw id -> name (semantic-kitti.yaml `labels`)
KITTI_RAW_NAMES: dict[int, str] = {
    0: "unlabeled", 1: "outlier", 10: "car", 11: "bicycle", 13: "bus", 15: "motorcycle",
    16: "on-rails", 18: "truck", 20: "other-vehicle", 30: "person", 31: "bicyclist",
    32: "motorcyclist", 40: "road", 44: "parking", 48: "sidewalk", 49: "other-ground",
    50: "building", 51: "fence", 52: "other-structure", 60: "lane-marking", 70: "vegetation",
    71: "trunk", 72: "terrain", 80: "pole", 81: "traffic-sign", 99: "other-object",
    252: "moving-car", 253: "moving-bicyclist", 254: "moving-person", 255: "moving-motorcyclist",
    256: "moving-on-rails", 257: "moving-bus", 258: "moving-truck", 259: "moving-other-vehicle",
}

# raw id -> BGR colour (semantic-kitti.yaml `color_map`)
KITTI_RAW_BGR: dict[int, tuple[int, int, int]] = {
    0: (0, 0, 0), 1: (0, 0, 255), 10: (245, 150, 100), 11: (245, 230, 100), 13: (250, 80, 100),
    15: (150, 60, 30), 16: (255, 0, 0), 18: (180, 30, 80), 20: (255, 0, 0), 30: (30, 30, 255),
    31: (200, 40, 255), 32: (90, 30, 150), 40: (255, 0, 255), 44: (255, 150, 255), 48: (75, 0, 75),
    49: (75, 0, 175), 50: (0, 200, 255), 51: (50, 120, 255), 52: (0, 150, 255), 60: (170, 255, 150),
    70: (0, 175, 0), 71: (0, 60, 135), 72: (80, 240, 150), 80: (150, 240, 255), 81: (0, 0, 255),
    99: (255, 255, 50), 252: (245, 150, 100), 256: (255, 0, 0), 253: (200, 40, 255),
    254: (30, 30, 255), 255: (90, 30, 150), 257: (250, 80, 100), 258: (180, 30, 80), 259: (255, 0, 0),
}

# raw id -> share of all points (semantic-kitti.yaml `content`), for reference histograms
KITTI_RAW_CONTENT: dict[int, float] = {
    0: 0.018889854628292943, 1: 0.0002937197336781505, 10: 0.040818519255974316,
    11: 0.00016609538710764618, 13: 2.7879693665067774e-05, 15: 0.00039838616015114444, 16: 0.0,
    18: 0.0020633612104619787, 20: 0.0016218197275284021, 30: 0.00017698551338515307,
    31: 1.1065903904919655e-08, 32: 5.532951952459828e-09, 40: 0.1987493871255525,
    44: 0.014717169549888214, 48: 0.14392298360372, 49: 0.0039048553037472045,
    50: 0.1326861944777486, 51: 0.0723592229456223, 52: 0.002395131480328884,
    60: 4.7084144280367186e-05, 70: 0.26681502148037506, 71: 0.006035012012626033,
    72: 0.07814222006271769, 80: 0.002855498193863172, 81: 0.0006155958086189918,
    99: 0.009923127583046915, 252: 0.001789309418528068, 253: 0.00012709999297008662,
    254: 0.00016059776092534436, 255: 3.745553104802113e-05, 256: 0.0,
    257: 0.00011351574470342043, 258: 0.00010157861367183268, 259: 4.3840131989471124e-05,
}

# raw id -> learning id (semantic-kitti.yaml `learning_map`)
KITTI_LEARNING_MAP: dict[int, int] = {
    0: 0, 1: 0, 10: 1, 11: 2, 13: 5, 15: 3, 16: 5, 18: 4, 20: 5, 30: 6, 31: 7, 32: 8, 40: 9,
    44: 10, 48: 11, 49: 12, 50: 13, 51: 14, 52: 0, 60: 9, 70: 15, 71: 16, 72: 17, 80: 18, 81: 19,
    99: 0, 252: 1, 253: 7, 254: 6, 255: 8, 256: 5, 257: 5, 258: 4, 259: 5,
}

# learning id -> raw id (semantic-kitti.yaml `learning_map_inv`)
KITTI_LEARNING_MAP_INV: dict[int, int] = {
    0: 0, 1: 10, 2: 11, 3: 15, 4: 18, 5: 20, 6: 30, 7: 31, 8: 32, 9: 40, 10: 44, 11: 48, 12: 49,
    13: 50, 14: 51, 15: 70, 16: 71, 17: 72, 18: 80, 19: 81,
}

INDOOR_NAMES = ["empty", "floor", "wall", "ceiling", "door", "window", "table", "chair", "sofa",
                "bed", "cabinet", "shelf", "other"]
INDOOR_RGB = [(0, 0, 0), (152, 223, 138), (174, 199, 232), (220, 220, 180), (214, 39, 40),
              (197, 176, 213), (255, 152, 150), (188, 189, 34), (140, 86, 75), (255, 187, 120),
              (31, 119, 180), (148, 103, 189), (127, 127, 127)]


@dataclass(frozen=True)
class Taxonomy:
    """A label set: learning ids 0..C-1 (0 = empty) and the raw ids files store.

    `learning_map` maps raw id -> learning id, `learning_map_inv` learning id -> raw id.
    `colors` is RGB uint8 [C, 3] indexed by learning id.
    """

    name: str
    class_names: tuple[str, ...]
    colors: np.ndarray = field(repr=False)
    learning_map: dict[int, int] = field(repr=False)
    learning_map_inv: dict[int, int] = field(repr=False)

    @property
    def num_classes(self) -> int:
        return len(self.class_names)

    @cached_property
    def _to_learning_lut(self) -> np.ndarray:
        lut = np.full(max(self.learning_map) + 1, -1, dtype=np.int32)
        for raw, learn in self.learning_map.items():
            lut[raw] = learn
        return lut

    @cached_property
    def _to_raw_lut(self) -> np.ndarray:
        lut = np.zeros(256, dtype=np.uint16)
        for learn, raw in self.learning_map_inv.items():
            lut[learn] = raw
        return lut

    def to_learning(self, raw: np.ndarray, source: str = "labels") -> np.ndarray:
        """Map raw semantic ids (any int array; instance bits above 16 are dropped) to uint8 learning ids.

        Raises DataFormatError naming `source` and the offending ids if any id is unknown.
        """
        semantic = np.asarray(raw).astype(np.int64) & 0xFFFF
        lut = self._to_learning_lut
        known = semantic < lut.size
        out = np.full(semantic.shape, -1, dtype=np.int32)
        out[known] = lut[semantic[known]]
        if (out < 0).any():
            bad = np.unique(semantic[out < 0])[:10].tolist()
            raise DataFormatError(
                f"{source}: unknown {self.name} label ids {bad}; expected one of {sorted(self.learning_map)}"
            )
        return out.astype(np.uint8)

    def to_raw(self, learning: np.ndarray) -> np.ndarray:
        """Map learning ids to raw ids (uint16); IGNORE (255) maps to 0 as in the official files."""
        learning = np.asarray(learning)
        bad = (learning >= self.num_classes) & (learning != IGNORE)
        if bad.any():
            raise DataFormatError(
                f"learning ids must be < {self.num_classes} or {IGNORE}, got {np.unique(learning[bad])[:10]}"
            )
        return self._to_raw_lut[learning.astype(np.uint8)]

    def color_of(self, learning: np.ndarray) -> np.ndarray:
        """RGB uint8 [..., 3] for learning ids; IGNORE is drawn grey."""
        palette = np.full((256, 3), 128, dtype=np.uint8)
        palette[: self.num_classes] = self.colors
        return palette[np.asarray(learning).astype(np.uint8)]


def _kitti() -> Taxonomy:
    names = tuple(KITTI_RAW_NAMES[KITTI_LEARNING_MAP_INV[i]] for i in range(20))
    names = ("empty",) + names[1:]
    rgb = np.array([KITTI_RAW_BGR[KITTI_LEARNING_MAP_INV[i]][::-1] for i in range(20)], dtype=np.uint8)
    return Taxonomy("semantic_kitti", names, rgb, dict(KITTI_LEARNING_MAP), dict(KITTI_LEARNING_MAP_INV))


def _indoor() -> Taxonomy:
    ids = {i: i for i in range(len(INDOOR_NAMES))}
    return Taxonomy("indoor", tuple(INDOOR_NAMES), np.array(INDOOR_RGB, dtype=np.uint8), ids, dict(ids))


SEMANTIC_KITTI = _kitti()
INDOOR = _indoor()
TAXONOMIES = {t.name: t for t in (SEMANTIC_KITTI, INDOOR)}
