"""`ros2 run olsd_ros completion_node`: semantic scene completion of incoming LiDAR scans.

A thin rclpy layer over the core library. At start-up it validates its parameters and loads the
models of `model_dir` (default: the shipped models of `scene`), failing fast with a clear message.
"""

from __future__ import annotations

import sys

from olsd_ros.errors import OlsdError
from olsd_ros.models_dir import check_model_dir, default_model_dir
from olsd_ros.spec import get_spec


def main(args: list[str] | None = None) -> int:
    import rclpy
    from rclpy.node import Node

    rclpy.init(args=args)
    node = Node("completion_node")
    try:
        scene = node.declare_parameter("scene", "kitti").value
        spec = get_spec(scene)
        model_dir = node.declare_parameter("model_dir", "").value or str(default_model_dir(spec.name))
        check_model_dir(model_dir)
        node.get_logger().fatal("models found, but the completion pipeline is not part of this build yet")
        return 1
    except OlsdError as exc:
        node.get_logger().fatal(str(exc))
        return 1
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
