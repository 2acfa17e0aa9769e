# Parameters of the simulated robot (ros2 run dmp_glde_ros mock_robot --ros-args --params-file ...),
# set up for the sample joint model (bags/joint_demos): 7 joints at the demonstrations' start.
# Every parameter is documented by `ros2 param describe /mock_robot <name>` and in docs/robots.md.
mock_robot:
  ros__parameters:
    space: joint                       # joint | cartesian
    joint_names: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
    initial_positions: [0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8]
    command_topic: ''                  # '': joint_trajectory_controller/joint_trajectory (relative: follows the namespace)
    state_topic: ''                    # '': joint_states (reliable, as joint_state_broadcaster)
    rate_hz: 200.0                     # 100 .. 1000
    held_joints: []                    # settable at runtime: ros2 param set /mock_robot held_joints "[joint2]"
    velocity_max: [2.0]                # rad/s, one value or one per joint
    acceleration_max: [20.0]           # rad/s^2
    position_min: []
    position_max: []
    lag_time_constant: 0.02            # s
    executor_type: single_threaded     # single_threaded | events
