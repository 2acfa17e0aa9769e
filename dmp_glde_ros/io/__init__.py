"""Reading and writing demonstrations and models (rosbags; no rclpy)."""
