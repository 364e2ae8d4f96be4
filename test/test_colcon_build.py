"""`colcon build` of the repo gives what `ros2 run olsd_ros completion_node` needs on a full ROS install."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # colcon: `make test-all`

REPO = Path(__file__).resolve().parents[1]
SKIP = shutil.ignore_patterns(".venv", "build", "install", "log", "*.egg-info", "__pycache__", ".git",
                              "demo_out", "runs", ".pytest_cache", ".ruff_cache", ".hypothesis")


def test_colcon_build_installs_ros2_run_layout(tmp_path):
    src = tmp_path / "src" / "olsd_ros"
    shutil.copytree(REPO, src, ignore=SKIP)
    colcon = Path(sys.executable).parent / "colcon"
    result = subprocess.run(
        [str(colcon), "--log-base", "log", "build", "--base-paths", "src"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    prefix = tmp_path / "install" / "olsd_ros"
    node = prefix / "lib" / "olsd_ros" / "completion_node"
    assert node.is_file() and os.access(node, os.X_OK)
    assert (prefix / "lib" / "olsd_ros" / "olsd").is_file()
    assert (prefix / "share" / "olsd_ros" / "package.xml").read_text() == (REPO / "package.xml").read_text()
    assert (prefix / "share" / "ament_index" / "resource_index" / "packages" / "olsd_ros").is_file()
    assert (prefix / "share" / "olsd_ros" / "launch_configs" / "fastdds_large_data.xml").is_file()
    # the installed entry point runs from the install space, not from the source tree
    site = next((prefix / "lib").glob("python3*/site-packages"))
    env = {**os.environ, "PYTHONPATH": str(site)}
    out = subprocess.run([str(prefix / "lib" / "olsd_ros" / "olsd"), "--help"], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and "voxelize" in out.stdout, out.stderr
    probe = subprocess.run([sys.executable, "-c", "import olsd_ros; print(olsd_ros.__file__)"], cwd=tmp_path,
                           env={**env, "PYTHONNOUSERSITE": "1"}, capture_output=True, text=True)
    assert str(site) in probe.stdout
