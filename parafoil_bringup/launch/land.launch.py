"""Fly the default mission with a full ROS 2 install: `ros2 launch parafoil_bringup land.launch.py`.

Mirrors `ros2 run parafoil_bringup land`: recorder, guidance (SCP guidance_node or EM em_node),
control and sim on sim time (the sim owns /clock), each with its package's parameter file.
Arguments: guidance:=scp|em, seed:=N, bag:=DIR (the recorder's output).
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, RegisterEventHandler
from launch.conditions import IfCondition, UnlessCondition
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration, PythonExpression
from launch_ros.actions import Node


def _config(pkg, name):
    return os.path.join(get_package_share_directory(pkg), "config", name)


def generate_launch_description():
    sim_time = {"use_sim_time": True}
    guidance, seed, bag = LaunchConfiguration("guidance"), LaunchConfiguration("seed"), LaunchConfiguration("bag")
    is_em = PythonExpression(["'", guidance, "' == 'em'"])
    sim = Node(package="parafoil_sim", executable="sim_node", name="parafoil_sim", output="screen",
               parameters=[_config("parafoil_sim", "sim.yaml"),
                           {"seed": seed, "exit_on_touchdown": True, "start_when_subscribers": 3}])
    return LaunchDescription([
        DeclareLaunchArgument("guidance", default_value="scp", description="scp (guidance_node) or em (em_node)"),
        DeclareLaunchArgument("seed", default_value="1", description="turbulence / noise seed of the mission"),
        DeclareLaunchArgument("bag", default_value="runs/launch/bag", description="recorder output directory"),
        Node(package="parafoil_bringup", executable="recorder", name="parafoil_recorder", output="screen",
             parameters=[{"output": bag}, sim_time]),
        Node(package="parafoil_guidance", executable="guidance_node", name="parafoil_guidance", output="screen",
             parameters=[_config("parafoil_guidance", "guidance.yaml"), sim_time], condition=UnlessCondition(is_em)),
        Node(package="parafoil_guidance", executable="em_node", name="parafoil_guidance", output="screen",
             parameters=[_config("parafoil_guidance", "em.yaml"), sim_time], condition=IfCondition(is_em)),
        Node(package="parafoil_control", executable="control_node", name="parafoil_control", output="screen",
             parameters=[_config("parafoil_control", "control.yaml"), sim_time]),
        sim,
        # the sim exits at touchdown: stop the others (the recorder closes its bag on shutdown)
        RegisterEventHandler(OnProcessExit(target_action=sim, on_exit=[EmitEvent(event=Shutdown())])),
    ])
