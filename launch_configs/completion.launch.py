"""Launch the semantic completion node (full ROS 2 installs; needs `launch`, `launch_ros`, ament_index).

    ros2 launch olsd_ros completion.launch.py cloud_topic:=/velodyne_points scene:=kitti device:=auto rviz:=true

Loads `completion.yaml` from share/olsd_ros/launch_configs (override with params_file:=...), remaps the
node's `cloud_in` to `cloud_topic`, and points Fast DDS at the shipped large-data profile (a bigger
shared-memory segment, without which MB-sized best-effort clouds are dropped; DESIGN section 5).
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, SetEnvironmentVariable
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    configs = os.path.join(get_package_share_directory("olsd_ros"), "launch_configs")
    arguments = [
        DeclareLaunchArgument("cloud_topic", default_value="/velodyne_points",
                              description="PointCloud2 topic remapped to the node's cloud_in"),
        DeclareLaunchArgument("scene", default_value="kitti", choices=["kitti", "indoor"],
                              description="scene preset of the models"),
        DeclareLaunchArgument("device", default_value="auto", choices=["auto", "cpu", "cuda"],
                              description="torch device for inference"),
        DeclareLaunchArgument("params_file", default_value=os.path.join(configs, "completion.yaml"),
                              description="ROS 2 parameters file of completion_node"),
        DeclareLaunchArgument("fastdds_profile", default_value=os.path.join(configs, "fastdds_large_data.xml"),
                              description="Fast DDS XML profile (FASTRTPS_DEFAULT_PROFILES_FILE)"),
        DeclareLaunchArgument("rviz", default_value="false", choices=["true", "false"],
                              description="also start RViz2 with olsd.rviz"),
    ]
    node = Node(
        package="olsd_ros",
        executable="completion_node",
        name="completion_node",
        output="screen",
        emulate_tty=True,
        parameters=[LaunchConfiguration("params_file"),
                    {"scene": LaunchConfiguration("scene"), "device": LaunchConfiguration("device")}],
        remappings=[("cloud_in", LaunchConfiguration("cloud_topic"))],
    )
    rviz = Node(
        package="rviz2",
        executable="rviz2",
        name="rviz2",
        arguments=["-d", os.path.join(configs, "olsd.rviz")],
        condition=IfCondition(LaunchConfiguration("rviz")),
    )
    profile = SetEnvironmentVariable("FASTRTPS_DEFAULT_PROFILES_FILE", LaunchConfiguration("fastdds_profile"))
    return LaunchDescription([*arguments, profile, node, rviz])
