# pick-and-place: written by paci new/edit (fields: docs/task-file.md)
version: 1
name: pick-and-place
units: {angles: deg}
robot: {model: edo}

scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
  locations:
    P: {xyz: [0.3, -0.2, 0.05], rpy: [0.0, 180.0, 0.0]}

segments:
  # 1. user_defined, limited_time_stop
  - id: approach
    description: Above the part, tool down.
    plan: {technique: user_defined, goal: {location: P, offset: [0.0, 0.0, 0.1]}, acceleration_scale: 0.8}
    behavior: limited_time_stop
  # 2. tool_operation, robot_trajectory_restrictive
  - id: grip
    plan: {technique: tool_operation, action: close, width: 0.028}
    behavior: robot_trajectory_restrictive
