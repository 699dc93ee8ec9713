"""ROS-free simulation core: importable without rclpy."""
