"""ROS-free: the 3D scene of a flight as plain data (importable without rclpy or the SDK)."""
