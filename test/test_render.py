import matplotlib.image as mpimg
import numpy as np

from olsd_ros.cli.main import main
from olsd_ros.data import semantickitti as sk
from olsd_ros.spec import KITTI
from olsd_ros.taxonomy import SEMANTIC_KITTI
from olsd_ros.viz.bev import grid_bev, scan_bev, top_labels


def test_top_labels_and_orientation():
    grid = np.zeros(KITTI.grid, dtype=np.uint8)
    grid[0, 0, 3] = 9  # road under ...
    grid[0, 0, 7] = 1  # ... a car: the car is on top
    grid[255, 255, 0] = 13
    assert top_labels(grid)[0, 0] == 1 and top_labels(grid)[1, 1] == 0
    image = grid_bev(grid, SEMANTIC_KITTI)
    # x forward points up and y left points left: voxel (0, 0) (near, rightmost) is the bottom-right pixel
    assert image[-1, -1].tolist() == SEMANTIC_KITTI.colors[1].tolist()
    assert image[0, 0].tolist() == SEMANTIC_KITTI.colors[13].tolist()
    assert image[5, 5].tolist() == [255, 255, 255]


def test_scan_bev_colours_by_label(kitti_seq):
    scan = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")
    labels = SEMANTIC_KITTI.to_learning(sk.read_point_labels(kitti_seq / "labels" / "000000.label"))
    image = scan_bev(scan, KITTI, SEMANTIC_KITTI, labels)
    road = (image == SEMANTIC_KITTI.colors[9]).all(axis=2).sum()
    assert image.shape == (256, 256, 3) and road > 1000


def test_render_cli_side_by_side(tmp_path, kitti_seq):
    out = tmp_path / "bev.png"
    rc = main(["render", "--scan", str(kitti_seq / "velodyne" / "000000.bin"),
               "--scan-labels", str(kitti_seq / "labels" / "000000.label"),
               "--input", str(kitti_seq / "voxels" / "000000.bin"),
               "--truth", str(kitti_seq / "voxels" / "000000.invalid"), "--out", str(out)])
    assert rc == 0
    png = mpimg.imread(out)
    assert png.shape[1] > 2.5 * png.shape[0]  # three panels side by side
    assert main(["render", "--out", str(tmp_path / "none.png")]) == 2
    assert not (tmp_path / "none.png").exists()
