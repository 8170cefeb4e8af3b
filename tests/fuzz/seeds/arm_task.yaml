# A three-joint URDF arm (arm.urdf beside this file): the fuzz suite's seed for URDF robots.
version: 1
name: urdf-arm
robot:
  model: {urdf: arm.urdf, tool_frame: tool, acceleration_limits: [3, 3, 3]}
  home: [0, 0, 0]
scene:
  obstacles:
    - {name: post, kind: box, size: [0.05, 0.05, 0.3], pose: {xyz: [0.5, 0.5, 0.15]}}
  locations:
    A: {xyz: [0.25, 0.1, 0.55]}
segments:
  - id: reach
    plan: {technique: user_defined, goal: {joints: [0.5, 0.3, 0.4]}}
    behavior: limited_time_stop
  - id: back
    plan: {technique: user_defined, goal: {joints: [0, 0, 0]}}
    behavior: robot_trajectory_restrictive
