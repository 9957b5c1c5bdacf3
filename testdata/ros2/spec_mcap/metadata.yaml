rosbag2_bagfile_information:
  version: 8
  storage_identifier: mcap
  duration:
    nanoseconds: 491000000
  starting_time:
    nanoseconds_since_epoch: 1700000000123456789
  message_count: 101
  topics_with_message_count:
    - topic_metadata:
        name: /joint_states
        type: sensor_msgs/msg/JointState
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: 50
    - topic_metadata:
        name: /ft_sensor/wrench
        type: geometry_msgs/msg/WrenchStamped
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: 50
    - topic_metadata:
        name: /camera/depth/points
        type: sensor_msgs/msg/PointCloud2
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: 1
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - spec_mcap_0.mcap
  files:
    - path: spec_mcap_0.mcap
      starting_time:
        nanoseconds_since_epoch: 1700000000123456789
      duration:
        nanoseconds: 491000000
      message_count: 101
  custom_data: ~
  ros_distro: jazzy
