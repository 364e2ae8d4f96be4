"""The scan's evidence as per-node condition of stage 2: float32 [K, cx, cy, cz] per scan, gathered per graph node.

Cell channels (`K = len(STRUCTURE_FEATURES) + num_classes - 1`, in this order):
  the stage-1 scan features (olsd_ros.structure.condition.FEATURES: tri-state, point count, fill, column
  extremes, height), then the share of the cell's labeled hit voxels per class 1..C-1 (the cloud's own labels,
  or the segmentation front end's for a geometry-only cloud; all 0 where the cell holds no labeled hit).
A node of the depth-5 dual graph takes its cell's channels; a leaf of depth full..4 (an empty region) the mean
over the cells it covers (cells outside the scene volume count as zeros). A dropped condition is all zeros.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F

from olsd_ros.latent.graphs import LATENT_DEPTH
from olsd_ros.octree.graphs import OctreeGraphs
from olsd_ros.spec import SceneSpec
from olsd_ros.structure.condition import FEATURES as STRUCTURE_FEATURES
from olsd_ros.structure.condition import scan_features
from olsd_ros.taxonomy import IGNORE


def num_channels(num_classes: int) -> int:
    """K, the cell channels for a spec of `num_classes` classes (empty included)."""
    return len(STRUCTURE_FEATURES) + num_classes - 1


def class_shares(hit_labels: np.ndarray, spec: SceneSpec) -> np.ndarray:
    """float32 [C-1, cx, cy, cz]: per coarse cell, the share of its labeled hit voxels of each class 1..C-1.

    hit_labels: uint8 [X, Y, Z] learning ids at hits (0 = no hit, IGNORE = hit without a label).
    """
    (cx, cy, cz), (fx, fy, fz), c = spec.coarse, spec.coarse_factor, spec.num_classes
    labels = np.where(hit_labels == IGNORE, 0, hit_labels).astype(np.int64)
    cell = ((np.arange(spec.grid[0]) // fx)[:, None, None] * cy + (np.arange(spec.grid[1]) // fy)[None, :, None]) \
        * cz + (np.arange(spec.grid[2]) // fz)[None, None, :]
    labeled = labels > 0
    counts = np.bincount(cell[labeled] * c + labels[labeled], minlength=cx * cy * cz * c).reshape(cx, cy, cz, c)
    shares = counts[..., 1:] / np.maximum(counts.sum(-1, keepdims=True), 1)
    return np.moveaxis(shares, -1, 0).astype(np.float32)


def cell_condition(scan_features: np.ndarray, hit_labels: np.ndarray | None, spec: SceneSpec) -> np.ndarray:
    """float32 [K, cx, cy, cz]: stage-1 scan features [9, cx, cy, cz] and the class shares of hit_labels
    (None: no labels at all, the class channels are 0)."""
    if hit_labels is None:
        shares = np.zeros((spec.num_classes - 1, *spec.coarse), dtype=np.float32)
    else:
        shares = class_shares(hit_labels, spec)
    return np.concatenate([scan_features.astype(np.float32), shares])


def node_condition(graphs: OctreeGraphs, cells: torch.Tensor) -> torch.Tensor:
    """float32 [N5, K] on the rows of graphs' depth-5 graph from cells float [B, K, cx, cy, cz] (sides <= 32)."""
    g, octree = graphs.graphs[LATENT_DEPTH], graphs.octree
    b, k = cells.shape[:2]
    n = 1 << LATENT_DEPTH
    cube = cells.new_zeros(b, k, n, n, n)
    cube[:, :, : cells.shape[2], : cells.shape[3], : cells.shape[4]] = cells
    out = cells.new_zeros(g.num_nodes, k)
    for e in range(g.full_depth, LATENT_DEPTH + 1):
        rows = torch.nonzero(g.node_depth == e).squeeze(1)
        if rows.numel() == 0:
            continue
        level = cube if e == LATENT_DEPTH else F.avg_pool3d(cube, 1 << (LATENT_DEPTH - e))
        idx = g.node_index[rows]
        c, bi = octree.coord[e][idx].long(), octree.batch[e][idx].long()
        out[rows] = level[bi, :, c[:, 0], c[:, 1], c[:, 2]]
    return out


def scan_condition(points: np.ndarray, hit_labels: np.ndarray | None, spec: SceneSpec, max_range: float = 80.0,
                   features: np.ndarray | None = None, margin: str = "voxel") -> np.ndarray:
    """float32 [K, cx, cy, cz] of a scan: points [N, >=3] (sensor frame, m; finite, within max_range) and its hit
    labels uint8 [X, Y, Z] (None: none); features: its stage-1 scan features if already computed, else carved
    with `margin` (grid.carving.MARGINS)."""
    if features is None:
        features = scan_features(points, spec, max_range, margin=margin)
    return cell_condition(features, hit_labels, spec)
