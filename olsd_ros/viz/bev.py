"""Bird's-eye views (BEV) in the taxonomy colours: x (forward) points up, y (left) points left.

Images are RGB uint8 [H, W, 3] with one pixel per voxel column of the spec grid.
"""

from __future__ import annotations

import os

import numpy as np

from olsd_ros.grid.voxelize import voxel_indices
from olsd_ros.spec import SceneSpec
from olsd_ros.taxonomy import IGNORE, Taxonomy

BACKGROUND = np.array([255, 255, 255], dtype=np.uint8)


def _to_image(columns: np.ndarray) -> np.ndarray:
    """[X, Y, ...] in grid order -> [H=X, W=Y, ...] with x up and y left."""
    return columns[::-1, ::-1]


def top_labels(grid: np.ndarray) -> np.ndarray:
    """uint8 [X, Y]: the label of the highest non-empty voxel per column (0 where the column is empty)."""
    filled = grid > 0
    top = grid.shape[2] - 1 - np.argmax(filled[:, :, ::-1], axis=2)
    labels = np.take_along_axis(grid, top[:, :, None], axis=2)[:, :, 0]
    return np.where(filled.any(axis=2), labels, 0).astype(np.uint8)


def grid_bev(grid: np.ndarray, taxonomy: Taxonomy, invalid: np.ndarray | None = None) -> np.ndarray:
    """RGB BEV of a learning-id grid [X, Y, Z] (uint8; IGNORE drawn grey); `invalid` columns drawn light grey."""
    top = top_labels(grid)
    image = taxonomy.color_of(top)
    image[top == 0] = BACKGROUND
    if invalid is not None:
        image[invalid.all(axis=2) & (top == 0)] = (225, 225, 225)
    return _to_image(image)


def scan_bev(points: np.ndarray, spec: SceneSpec, taxonomy: Taxonomy,
             learning_labels: np.ndarray | None = None) -> np.ndarray:
    """RGB BEV of points [N, >=3] in the spec volume: label colours, or a height ramp without labels."""
    idx, keep = voxel_indices(points, spec)
    image = np.tile(BACKGROUND, (spec.grid[0], spec.grid[1], 1))
    order = np.argsort(idx[:, 2], kind="stable")  # draw low points first, so the top one wins
    idx = idx[order]
    if learning_labels is not None:
        lab = np.asarray(learning_labels)[keep][order]
        colors = taxonomy.color_of(np.where(lab == 0, IGNORE, lab))
    else:
        import matplotlib

        heights = idx[:, 2] / max(spec.grid[2] - 1, 1)
        colors = (matplotlib.colormaps["viridis"](heights)[:, :3] * 255).astype(np.uint8)
    image[idx[:, 0], idx[:, 1]] = colors
    return _to_image(image)


def save_panels(path: str | os.PathLike, panels: list[tuple[str, np.ndarray]], taxonomy: Taxonomy,
                spec: SceneSpec, legend_ids: np.ndarray | None = None,
                bounds: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """Write panels side by side with titles, metric axes and a class legend to a PNG (atomically)."""
    save_panel_grid(path, [panels], taxonomy, spec, legend_ids, bounds)


def save_panel_grid(path: str | os.PathLike, rows: list[list[tuple[str, np.ndarray]]], taxonomy: Taxonomy,
                    spec: SceneSpec, legend_ids: np.ndarray | None = None,
                    bounds: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """Write rows of titled panels (all rows as long as the first) with one class legend to a PNG (atomically);
    the axes span the spec's volume, or `bounds` (lower, upper corners in m: a fused map's window)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    from olsd_ros.data.atomic import atomic_path

    lower, upper = (spec.lower, spec.upper) if bounds is None else bounds
    x0, y0 = lower[:2]
    x1, y1 = upper[:2]
    cols = len(rows[0])
    fig, axes = plt.subplots(len(rows), cols, figsize=(4.2 * cols + 1.8, 4.8 * len(rows)), squeeze=False)
    for ax_row, panels in zip(axes, rows, strict=True):
        for ax, (title, image) in zip(ax_row, panels, strict=True):
            ax.imshow(image, extent=(y1, y0, x0, x1), interpolation="nearest")
            ax.set_title(title)
            ax.set_xlabel("y [m]")
            ax.set_ylabel("x [m]")
    ids = range(1, taxonomy.num_classes) if legend_ids is None else [int(i) for i in legend_ids if 0 < i < 255]
    handles = [Patch(color=taxonomy.colors[i] / 255.0, label=taxonomy.class_names[i]) for i in ids]
    fig.legend(handles=handles, loc="center right", fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0, 1 - 1.6 / fig.get_figwidth(), 1))
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
