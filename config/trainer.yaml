# Parameters of the trainer node:  trainer --ros-args --params-file config/trainer.yaml
# (installed: share/dmp_glde_ros/config/trainer.yaml). A relative bag path is found from the
# working directory, else in the package's share folder: bags/joint_demos is the sample bag
# of the repository root and of an install (share/dmp_glde_ros/bags/joint_demos).
# Empty lists (joint_names, windows) are left out: they mean "all". dt and cutoff_hz are
# left at their defaults (native rate, automatic cutoff): on segment 0 of the sample bag they
# fit to 0.69 mrad where dt 0.01 and cutoff_hz 10 gave 1.01 mrad (dmp-glde fit, same seed).
# model_path is left out: the model goes to $ROS_HOME/dmp_glde_ros/model.json (~/.ros/...).
trainer:
  ros__parameters:
    bag_paths: [bags/joint_demos]
    topic: /joint_states
    # joint_names: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
    # For /tf demonstrations: parent_frame: base_link, child_frame: tool0
    time_base: header
    non_finite: drop
    rest_speed: 0.0
    rest_speed_floor: 0.01             # below it a recording is no demonstration (0: no floor)
    min_rest: 0.3
    min_duration: 0.2
    trim: true
    segments: [0]                      # the first of the sample bag's three reaches
    formulation: sct
    optimize_lds: true
    decoupled: true
    n_basis: 10
    n_updates: 25
    n_samples: 10
    # reproduction: LDS parameters judged by the model after the forcing-term fit (and its
    # convergence to moved goals); best keeps the optimized LDS only if that model is not
    # worse than the default LDS's (bench/bench_fit_quality.py, docs/training.md).
    cost: reproduction
    goal_cost_weight: -1.0
    lds_selection: best
    seed: 0
    forcing_scaling: true
    report: true
    record_dir: ''
    record_storage: sqlite3
