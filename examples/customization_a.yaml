# yaml-language-server: $schema=../schemas/task.schema.json
#
# Customization A: the collaborative assembly of the PACI paper (Lavit Nicora et al., 2020, §6).
# The e.DO picks the first component at location A, stacks it on the second component at C, lets
# the operator inspect the pair, carries the subassembly to the common assembly area B, where the
# operator has fixed the third component, lets the operator check the alignment, places it and
# goes back to its stand-by pose. The operator stands across the table and assembles the fourth
# component (location D) by hand.
#
# Frames and units: the robot base frame (x towards the operator, z up, origin on the table top
# at the J1 axis); positions in m, angles in degrees (units below). A location is the pose of the
# tool centre point (between the gripper fingers), tool pointing down.
version: 1
name: customization-a
description: Four-block assembly shared by the e.DO and one operator (paper case study).
units: {angles: deg}

robot:
  model: edo
  home: [0, 0, 0, 0, 0, 0]      # the vertical stand-by pose (also the calibration pose)

scene:
  obstacles:
    # The table the robot is mounted on; its top is the plane z = 0.
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
    # The operator's body when it does not move: torso and head across the table.
    - {name: operator_torso, kind: capsule, radius: 0.18, length: 0.5, pose: {xyz: [1.0, 0, 0.45]}}
    - {name: operator_head, kind: sphere, radius: 0.12, pose: {xyz: [1.0, 0, 0.95]}}
  locations:
    # Grasp poses. Blocks are 30 mm cubes; the fingers close around the upper half of a block.
    A: {xyz: [0.30, -0.25, 0.03], rpy: [0, 180, -39.8]}    # first component (yellow or blue)
    C: {xyz: [0.30, 0.25, 0.06], rpy: [0, 180, 39.8]}      # on top of the second component
    B: {xyz: [0.42, 0.0, 0.09], rpy: [0, 180, 0]}          # common assembly area, on the third
    D: {xyz: [0.25, -0.30, 0.03], rpy: [0, 180, -50.2]}    # fourth component (the operator's)

defaults:
  reaction_distance: 0.15   # t [m]: the robot reacts when the operator comes this close
  inflation_radius: 0.10    # R [m]: clearance kept by replanned paths (d = t - R = 0.05 m)
  planner: RRTConnect
  planning_budget: 20000    # validity checks per planned motion (planners stop on work, not time)

segments:
  # 1. From stand-by to above the first component: a large motion that may meet the operator.
  #    At half speed: at full speed (tool up to 0.47 m/s) the robot would need 0.22 m to stop
  #    short of a still operator, more than t - emergency distance = 0.12 m.
  - id: approach-A
    plan: {technique: user_defined, goal: {location: A, offset: [0, 0, 0.10]}, velocity_scale: 0.5}
    behavior: limited_time_stop
  # 2-4. Pick at A: precise, undisturbed moves.
  - id: descend-A
    plan:
      technique: relevant_trajectory
      waypoints: [{location: A}]
      velocity_scale: 0.5
    behavior: robot_trajectory_restrictive
  - id: grip-A
    plan: {technique: tool_operation, action: close, width: 0.028}
    behavior: robot_trajectory_restrictive
  - id: lift-A
    plan:
      technique: relevant_trajectory
      waypoints: [{location: A, offset: [0, 0, 0.10]}]
    behavior: robot_trajectory_non_restrictive
  # 5. Carry the component from A to C while the operator prepares B: the segment where the
  #    operator's forearm gets in the way in the paper's interaction cases 2 and 3.
  - id: transfer-A-C
    plan: {technique: user_defined, goal: {location: C, offset: [0, 0, 0.10]}}
    behavior: limited_time_stop
  # 6-8. Stack it on the second component.
  - id: descend-C
    plan:
      technique: relevant_trajectory
      waypoints: [{location: C}]
      velocity_scale: 0.5
    behavior: robot_trajectory_restrictive
  - id: release-C
    plan: {technique: tool_operation, action: open, width: 0.06}
    behavior: robot_trajectory_restrictive
  - id: retreat-C
    plan:
      technique: relevant_trajectory
      waypoints: [{location: C, offset: [0, 0, 0.10]}]
    behavior: robot_trajectory_non_restrictive
  # 9. The operator inspects the first two parts; ENTER resumes.
  - id: inspect-pair
    plan: {technique: tool_operation, action: wait, message: Inspect the stacked pair at C}
    behavior: human_contact
  # 10-12. Pick up the subassembly.
  - id: descend-sub
    plan:
      technique: relevant_trajectory
      waypoints: [{location: C}]
      velocity_scale: 0.5
    behavior: robot_trajectory_restrictive
  - id: grip-sub
    plan: {technique: tool_operation, action: close, width: 0.028}
    behavior: robot_trajectory_restrictive
  - id: lift-sub
    plan:
      technique: relevant_trajectory
      waypoints: [{location: C, offset: [0, 0, 0.10]}]
    behavior: robot_trajectory_non_restrictive
  # 13. To the assembly area: if the operator interferes here, they most likely occupy the goal,
  #     so going around cannot help; the robot waits as long as needed.
  - id: transfer-C-B
    plan: {technique: user_defined, goal: {location: B, offset: [0, 0, 0.10]}}
    behavior: unlimited_time_stop
  # 14. The operator checks the alignment of the carried subassembly.
  - id: inspect-sub
    plan: {technique: tool_operation, action: wait, message: Check the alignment over B}
    behavior: human_contact
  # 15-17. The last assembly step.
  - id: descend-B
    plan:
      technique: relevant_trajectory
      waypoints: [{location: B}]
      velocity_scale: 0.5
    behavior: robot_trajectory_restrictive
  - id: release-B
    plan: {technique: tool_operation, action: open, width: 0.06}
    behavior: robot_trajectory_restrictive
  - id: retreat-B
    plan:
      technique: relevant_trajectory
      waypoints: [{location: B, offset: [0, 0, 0.10]}]
    behavior: robot_trajectory_non_restrictive
  # 18-19. Out of the operator's way, then back to stand-by while the operator adds the fourth
  #        component and takes the finished product.
  - id: clear-area
    plan: {technique: user_defined, goal: {joints: [-60, 20, 60, 0, 60, 0]}}
    behavior: limited_time_stop
  - id: home
    plan: {technique: user_defined, goal: {joints: [0, 0, 0, 0, 0, 0]}, velocity_scale: 0.5}
    behavior: limited_time_stop   # at half speed, to stop within t - emergency (as approach-A)
