"""Semantic grids as what the node publishes, without ROS: voxel-centre clouds and per-class voxel lists.

A grid is uint8 [X, Y, Z] learning ids of a SceneSpec (0 = empty, 255 = occupied without a label, drawn grey).
node/messages.py turns these into rclpy messages, rosbag_messages.py into rosbags ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE


def class_name(spec: SceneSpec, learning_id: int) -> str:
    """The taxonomy name of a learning id ("unlabeled" for 255)."""
    return "unlabeled" if learning_id == IGNORE else spec.taxonomy.class_names[learning_id]


def occupied_voxels(grid: np.ndarray, spec: SceneSpec) -> tuple[np.ndarray, np.ndarray]:
    """Centres float32 [M, 3] and ids uint8 [M] of the non-empty voxels, in x-outermost order."""
    if grid.shape != spec.grid:
        raise ValueError(f"grid shape {grid.shape} does not match the {spec.name} grid {spec.grid}")
    index = np.argwhere(grid)
    return spec.voxel_centers(index), grid[tuple(index.T)]


def grid_cloud(grid: np.ndarray, spec: SceneSpec, confidence: np.ndarray | None = None) -> pc2.PointCloud:
    """x, y, z float32 voxel centres, `label` uint32 learning id, `rgb` packed float32 taxonomy colour, and with
    `confidence` (float [X, Y, Z] in [0, 1]) a float32 `confidence` field."""
    centers, ids = occupied_voxels(grid, spec)
    conf = None if confidence is None else confidence[tuple(np.argwhere(grid).T)]
    return voxel_cloud(centers, ids, spec, conf)


def voxel_cloud(centers: np.ndarray, ids: np.ndarray, spec: SceneSpec,
                confidence: np.ndarray | None = None) -> pc2.PointCloud:
    """The cloud of voxels given by centres float32 [M, 3] (m), learning ids uint8 [M] and optional confidence
    float [M]: fields x, y, z, label, rgb (, confidence)."""
    columns = [
        pc2.Column("x", centers[:, 0], pc2.FLOAT32), pc2.Column("y", centers[:, 1], pc2.FLOAT32),
        pc2.Column("z", centers[:, 2], pc2.FLOAT32), pc2.Column("label", ids.astype(np.uint32), pc2.UINT32),
        pc2.Column("rgb", pc2.pack_rgb(spec.taxonomy.color_of(ids)), pc2.FLOAT32),
    ]
    if confidence is not None:
        columns.append(pc2.Column("confidence", np.asarray(confidence, np.float32), pc2.FLOAT32))
    return pc2.pack_columns(columns)


@dataclass(frozen=True)
class ClassVoxels:
    """The voxels of one class: learning id, its name, colour r, g, b in [0, 1], centres float32 [M, 3] (m)."""

    learning_id: int
    name: str
    rgb: tuple[float, float, float]
    centers: np.ndarray


def class_voxels(grid: np.ndarray, spec: SceneSpec) -> list[ClassVoxels]:
    """One entry per class present in the grid, by learning id (what one CUBE_LIST marker each draws)."""
    return grouped_voxels(*occupied_voxels(grid, spec), spec)


def grouped_voxels(centers: np.ndarray, ids: np.ndarray, spec: SceneSpec) -> list[ClassVoxels]:
    """Voxel centres float32 [M, 3] with learning ids uint8 [M], grouped by class (by learning id)."""
    out = []
    for learning_id in np.unique(ids).tolist():
        r, g, b = (spec.taxonomy.color_of(np.uint8(learning_id)) / 255.0).tolist()
        out.append(ClassVoxels(learning_id, class_name(spec, learning_id), (r, g, b), centers[ids == learning_id]))
    return out
