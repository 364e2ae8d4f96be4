"""ROS 2 layer: the rclpy completion node, a thin shell over the core library."""
