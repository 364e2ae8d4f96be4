"""Shared fixtures: the real SemanticKITTI sample and the real PointCloud2 message.

Both live in test/data (a subset of the sample in ../shared/data, with its NOTICE), so the tests run from a clone
anywhere; `full_kitti_seq` is the whole sample in ../shared, and the tests that need it skip without it.

Tests run torch with one intra-op thread (also in subprocesses): on a busy 2-core machine two
OpenMP threads per process are several times slower than one.
"""

import os
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import pytest

DATA = Path(__file__).resolve().parent / "data"
KITTI_SEQ = DATA / "semantickitti_mini" / "sequences" / "00"
REAL_CLOUD = DATA / "pointcloud2_real" / "dds_message.bin"
FULL_KITTI_SEQ = Path(__file__).resolve().parents[2] / "shared" / "data" / "semantickitti_mini" / "sequences" / "00"


@pytest.fixture(scope="session")
def kitti_seq() -> Path:
    """Real SemanticKITTI sequence 00, frames 0-2 (scans, point labels; SSC input voxels of frame 0)."""
    if not KITTI_SEQ.is_dir():
        pytest.fail(f"real SemanticKITTI sample missing at {KITTI_SEQ}: it is part of the repository; restore it")
    return KITTI_SEQ


@pytest.fixture(scope="session")
def full_kitti_seq() -> Path:
    """The whole real sample (frames 0-9, SSC input voxels of frames 0, 5, ..., 45) in ../shared, else skip."""
    if not FULL_KITTI_SEQ.is_dir():
        pytest.skip(f"the full SemanticKITTI sample is not at {FULL_KITTI_SEQ} (clone the repo beside ../shared)")
    return FULL_KITTI_SEQ


@pytest.fixture(scope="session")
def real_cloud_path() -> Path:
    if not REAL_CLOUD.is_file():
        pytest.fail(f"real PointCloud2 message missing at {REAL_CLOUD}: it is part of the repository; restore it")
    return REAL_CLOUD


@pytest.fixture(scope="session")
def tiny_models(tmp_path_factory) -> Path:
    """A tiny pipeline model dir (vae/, structure/, latent/) trained once per session; tests only read it."""
    import torch
    from tiny_models import tiny_model_dir

    torch.set_num_threads(1)
    return tiny_model_dir(tmp_path_factory.mktemp("tiny_models"))
