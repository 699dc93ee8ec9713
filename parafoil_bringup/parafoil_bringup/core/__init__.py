"""ROS-free composition core: closed loop, campaigns, plots, bag files."""
