# Parameters of the executor node (ros2 run dmp_glde_ros executor --ros-args --params-file ...).
# Every parameter is documented by `ros2 param describe /executor <name>` and in docs/executor.md.
executor:
  ros__parameters:
    model_path: ''                     # empty: take the trainer's model from model_topic
    model_topic: trainer/model         # relative: the trainer of the same namespace
    rate_hz: 100.0
    output_kind: auto                  # auto | joint_trajectory | pose
    output_mode: stream                # stream | trajectory
    output_topic: ''                   # '': joint_trajectory_controller/joint_trajectory (joints), ~/pose_setpoint (Cartesian)
    goal_topic: ~/goal
    state_topic: ''                    # '': joint_states (joints), current_pose (Cartesian)
    state_timeout: 0.0                 # restart from a state newer than this, s (0: 2 periods)
    state_warn_age: 1.0                # ~/execute refuses a robot state older than this, s (see start_without_state)
    frame_id: ''
    time_scale: 1.0
    limit_action: clamp                # clamp | stop
    goal_filter_time_constant: 0.05
    max_duration_ratio: 2.0
    goal_tolerance: 0.001
    status_rate_hz: 10.0
    executor_type: single_threaded     # single_threaded | events
