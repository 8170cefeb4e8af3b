# yaml-language-server: $schema=../../schemas/task.schema.json
#
# A pick and place with the Franka Emika Panda and its hand (built-in model `panda`: the
# example-robot-data URDF with its collision meshes, convex hulls). The Panda stands on the table
# at the origin; the operator works across the table (+x). A location is the pose of
# panda_hand_tcp (between the fingertips), the hand pointing down.
version: 1
name: panda-pick-place
description: The Panda moves a 30 mm block from A to B past the operator.
units: {angles: deg}

robot:
  model: panda

scene:
  obstacles:
    - {name: table, kind: box, size: [1.4, 1.2, 0.04], pose: {xyz: [0.3, 0, -0.02]}}
    - {name: operator_torso, kind: capsule, radius: 0.18, length: 0.5, pose: {xyz: [1.1, 0, 0.45]}}
  locations:
    A: {xyz: [0.45, -0.30, 0.04], rpy: [180, 0, 0]}
    B: {xyz: [0.45, 0.30, 0.04], rpy: [180, 0, 0]}

defaults:
  reaction_distance: 0.15
  inflation_radius: 0.10
  planning_budget: 20000    # validity checks per planned motion

segments:
  - id: approach-A
    plan: {technique: user_defined, goal: {location: A, offset: [0, 0, 0.12]}, velocity_scale: 0.25}
    behavior: limited_time_stop
  - id: descend-A
    plan: {technique: relevant_trajectory, waypoints: [{location: A}], velocity_scale: 0.3}
    behavior: robot_trajectory_restrictive
  - id: grip-A
    plan: {technique: tool_operation, action: close, width: 0.028}
    behavior: robot_trajectory_restrictive
  - id: lift-A
    plan: {technique: relevant_trajectory, waypoints: [{location: A, offset: [0, 0, 0.12]}], velocity_scale: 0.3}
    behavior: robot_trajectory_restrictive
  - id: transfer-A-B
    plan: {technique: user_defined, goal: {location: B, offset: [0, 0, 0.12]}, velocity_scale: 0.3}
    behavior: limited_time_stop
  - id: descend-B
    plan: {technique: relevant_trajectory, waypoints: [{location: B}], velocity_scale: 0.3}
    behavior: robot_trajectory_restrictive
  - id: release-B
    plan: {technique: tool_operation, action: open, width: 0.06}
    behavior: robot_trajectory_restrictive
  - id: retreat
    plan: {technique: user_defined, goal: {location: B, offset: [0, 0, 0.12]}, velocity_scale: 0.25}
    behavior: limited_time_stop
