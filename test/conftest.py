"""Shared fixtures: the real SemanticKITTI sample and the real PointCloud2 message in ../shared."""

from pathlib import Path

import pytest

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data"
KITTI_SEQ = SHARED / "semantickitti_mini" / "sequences" / "00"
REAL_CLOUD = SHARED / "pointcloud2_real" / "dds_message.bin"


@pytest.fixture(scope="session")
def kitti_seq() -> Path:
    if not KITTI_SEQ.is_dir():
        pytest.fail(f"real SemanticKITTI sample missing at {KITTI_SEQ}: clone the repo beside ../shared")
    return KITTI_SEQ


@pytest.fixture(scope="session")
def real_cloud_path() -> Path:
    if not REAL_CLOUD.is_file():
        pytest.fail(f"real PointCloud2 message missing at {REAL_CLOUD}")
    return REAL_CLOUD
