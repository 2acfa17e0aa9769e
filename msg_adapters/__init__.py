"""Conversions between ROS 2 messages and numpy arrays / core types.

One module per message family: `joint_state`, `pose` (PoseStamped and quaternion helpers),
`tf` (TFMessage chains), `joint_trajectory`, plus `stamps` for time fields. Readers are duck
typed, so rosbags-deserialized and rclpy messages both work; builders return rclpy messages
and import their classes lazily, so importing this package needs no ROS installation.
"""
