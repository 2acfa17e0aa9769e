"""ROS-free numerical core: dynamical systems, DMPs, forcing terms, fitting, optimization.

Nothing below this package imports rclpy or ROS message types.
"""
