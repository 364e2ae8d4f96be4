"""An rclpy context for DDS tests: its own domain and the shipped large-message Fast DDS profile."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

PROFILE = Path(__file__).resolve().parents[1] / "launch_configs" / "fastdds_large_data.xml"


@contextmanager
def ros_test_context(domain_id: int) -> Iterator[Any]:
    """Yield an initialised rclpy Context on `domain_id`; the environment is restored afterwards."""
    saved = {k: os.environ.get(k) for k in ("FASTRTPS_DEFAULT_PROFILES_FILE", "ROS_DOMAIN_ID")}
    os.environ.update(FASTRTPS_DEFAULT_PROFILES_FILE=str(PROFILE), ROS_DOMAIN_ID=str(domain_id))
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, domain_id=domain_id)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
