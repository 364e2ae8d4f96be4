"""Shared fixtures: the real SemanticKITTI sample and the real PointCloud2 message in ../shared.

Tests run torch with one intra-op thread (also in subprocesses): on a busy 2-core machine two
OpenMP threads per process are several times slower than one.
"""

import os
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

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


@pytest.fixture(scope="session")
def tiny_models(tmp_path_factory) -> Path:
    """A tiny pipeline model dir (vae/, structure/, latent/) trained once per session; tests only read it."""
    import torch
    from tiny_models import tiny_model_dir

    torch.set_num_threads(1)
    return tiny_model_dir(tmp_path_factory.mktemp("tiny_models"))
