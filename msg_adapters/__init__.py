"""Conversions between ROS 2 messages and numpy arrays / core types."""
