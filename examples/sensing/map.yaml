# yaml-language-server: $schema=../../schemas/sensing-map.schema.json
#
# Sensing map of the example recording (docs/sensing.md): an Azure-Kinect-style body tracker
# publishing visualization_msgs/MarkerArray on /body_tracking_data, one sphere marker per joint,
# marker id = person id x 100 + joint index. The camera stands 1.6 m in front of the robot
# (across the table), 1.2 m up, facing the robot: its frame is the base frame turned half a
# turn about z.
version: 1
message: marker_array
topic: /body_tracking_data
transform: {xyz: [1.6, 0.0, 1.2], quat: [0, 0, 1, 0]}   # tracker frame -> robot base
markers: {person_stride: 100}
joints:            # joint index (id % 100) -> joint name
  0: pelvis
  3: neck
  12: shoulder_right
  13: elbow_right
  14: wrist_right
  26: head
parts:             # paci's capsules, per person
  - {name: torso, from: pelvis, to: neck, radius: 0.18}
  - {name: head, from: head, radius: 0.12}
  - {name: upper_arm, from: shoulder_right, to: elbow_right, radius: 0.05}
  - {name: forearm, from: elbow_right, to: wrist_right, radius: 0.045}
rate: 10           # the tracker publishes at 10 Hz
noise: 0.01        # its position error stays within 1 cm
