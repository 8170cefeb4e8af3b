# the URDF file does not exist
version: 1
name: t
robot:
  model: {urdf: robots/arm.urdf, tool_frame: tool0, acceleration_limits: [1, 1, 1, 1, 1, 1]}
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: limited_time_stop
