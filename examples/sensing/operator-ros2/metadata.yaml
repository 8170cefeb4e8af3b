rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 18000000000
  files:
  - duration:
      nanoseconds: 18000000000
    message_count: 181
    path: operator-ros2.db3
    starting_time:
      nanoseconds_since_epoch: 1765000000029999872
  message_count: 181
  relative_file_paths:
  - operator-ros2.db3
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1765000000029999872
  storage_identifier: sqlite3
  topics_with_message_count:
  - message_count: 181
    topic_metadata:
      name: /body_tracking_data
      offered_qos_profiles: []
      serialization_format: cdr
      type: visualization_msgs/msg/MarkerArray
      type_description_hash: 
        RIHS01_86cb8800b6fb05b5eff1abd7a56f62a5641d3ae9a1c29e78e67e704f1d067dcf
  version: 9
