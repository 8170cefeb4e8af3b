# Every technique, behaviour, target form and obstacle shape at least once.
version: 1
name: every-kind
units: {angles: deg}
robot: {model: edo, velocity_scale: 0.8, acceleration_scale: 0.5}
scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
    - {name: post, kind: cylinder, radius: 0.03, length: 0.4, pose: {xyz: [-0.4, 0.4, 0.2]}}
    - {name: lamp, kind: sphere, radius: 0.05, pose: {xyz: [-0.3, -0.4, 0.8]}}
    - {name: arm, kind: capsule, radius: 0.05, length: 0.3, pose: {xyz: [0.9, 0, 0.3], quat: [0, 0.7071068, 0, 0.7071068]}}
  locations:
    P: {xyz: [0.38, 0.15, 0.05], rpy: [0, 180, 21.5]}
defaults: {reaction_distance: 0.2, inflation_radius: 0.12, planner: BITstar, planning_budget: 4000}
segments:
  - id: by-joints
    plan: {technique: user_defined, goal: {joints: [10, 30, 60, 0, 60, 0]}, planner: PRM}
    behavior: {kind: limited_time_stop, costs: {replan: {base: 4}}, reaction_distance: 0.25}
  - id: by-pose
    plan:
      technique: user_defined
      goal: {pose: {xyz: [0.38, -0.15, 0.15], rpy: [0, 180, -21.5]}}
      velocity_scale: 0.5
    behavior: unlimited_time_stop
  - id: by-location
    plan: {technique: user_defined, start: previous, goal: {location: P, offset: [0, 0, 0.1]}}
    behavior: robot_trajectory_non_restrictive
  - id: along
    plan:
      technique: relevant_trajectory
      waypoints: [{location: P, offset: [0, 0, 0.05]}, {location: P}]
      interpolation: cartesian
    behavior: robot_trajectory_restrictive
  - id: grasp
    plan: {technique: tool_operation, action: close, width: 0.03}
    behavior: robot_trajectory_restrictive
  - id: check
    plan: {technique: tool_operation, action: wait}
    behavior: human_contact
  - id: around
    plan:
      technique: human_occupancy_volumes
      start: {joints: [20, 50, 60, 0, 60, 0]}
      goal: {joints: [-20, 50, 60, 0, 60, 0]}
      volumes: ../invalid/_support/volumes.yaml
    behavior: limited_time_stop
