"""Fusion of per-scan completions into one bounded semantic map in the odometry frame (no ROS)."""
