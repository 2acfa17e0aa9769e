"""ROS 2 nodes: the only part of dmp_glde_ros that imports rclpy."""
