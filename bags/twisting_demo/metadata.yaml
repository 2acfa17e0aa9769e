rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 3495659008
  files:
  - duration:
      nanoseconds: 3495659008
    message_count: 700
    path: twisting_demo.db3
    starting_time:
      nanoseconds_since_epoch: 1765500000000654336
  message_count: 700
  relative_file_paths:
  - twisting_demo.db3
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1765500000000654336
  storage_identifier: sqlite3
  topics_with_message_count:
  - message_count: 700
    topic_metadata:
      name: /demo_pose
      offered_qos_profiles: []
      serialization_format: cdr
      type: geometry_msgs/msg/PoseStamped
      type_description_hash: 
        RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8
  version: 9
