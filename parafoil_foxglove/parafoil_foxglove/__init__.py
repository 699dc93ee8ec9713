"""Live view of the flight for Foxglove (node.py); its ROS-free scene model is in core/."""
