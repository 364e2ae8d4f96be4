"""`completion_node` as its own process: the one start / stop used by `olsd demo`, `olsd soak` and the tests."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

STOP_TIMEOUT_S = 20.0
NODE_MODULE = "olsd_ros.node.completion_node"


def large_data_profile() -> Path:
    """launch_configs/fastdds_large_data.xml (source tree, else the install prefix's share/olsd_ros): without it
    Fast DDS drops most 2 MB scans on a new connection."""
    source = Path(__file__).resolve().parents[2] / "launch_configs" / "fastdds_large_data.xml"
    return source if source.is_file() else Path(sys.prefix) / "share" / "olsd_ros" / "launch_configs" / source.name


def node_command(model_dir: str | Path, cloud_topic: str = "/velodyne_points", params: dict[str, Any] | None = None,
                 executable: list[str] | None = None) -> list[str]:
    """The command line: `executable` (default: this Python, -m the node module) with the cloud topic remapped
    and `model_dir` plus `params` as ROS parameters."""
    args = ["--ros-args", "-r", f"cloud_in:={cloud_topic}", "-p", f"model_dir:={model_dir}"]
    for name, value in (params or {}).items():
        shown = str(value).lower() if isinstance(value, bool) else str(value)
        args += ["-p", f"{name}:={shown}"]
    return [*(executable or [sys.executable, "-m", NODE_MODULE]), *args]


def stop_node(proc: subprocess.Popen, timeout: float = STOP_TIMEOUT_S) -> int:
    """SIGINT, then wait (kill after `timeout` s); the exit code (-9 if it had to be killed)."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        return -9


@contextmanager
def node_process(command: list[str], domain: int, log: Path, env: dict[str, str] | None = None,
                 cwd: Path | None = None) -> Iterator[subprocess.Popen]:
    """Run `command` (see node_command) on ROS domain `domain` with the large-data profile, output to `log`, in its
    own session; stopped with SIGINT on exit (`proc.returncode` then holds its exit code, -9 if killed)."""
    env = {**os.environ, **(env or {}), "ROS_DOMAIN_ID": str(domain),
           "FASTRTPS_DEFAULT_PROFILES_FILE": str(large_data_profile()), "PYTHONUNBUFFERED": "1"}
    with open(log, "w") as out:
        proc = subprocess.Popen(command, env=env, stdout=out, stderr=subprocess.STDOUT, cwd=cwd,
                                start_new_session=True)
    try:
        yield proc
    finally:
        proc.returncode = stop_node(proc)
