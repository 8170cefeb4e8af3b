# A small e.DO task: the fuzz suite compiles it once and mutates the plan.
version: 1
name: small
units: {angles: deg}
robot:
  model: edo
  home: [0, 0, 0, 0, 0, 0]
segments:
  - id: reach
    plan: {technique: user_defined, goal: {joints: [20, 30, 40, 0, 40, 0]}}
    behavior: limited_time_stop
  - id: open
    plan: {technique: tool_operation, action: close, width: 0.05}
    behavior: robot_trajectory_restrictive
  - id: inspect
    plan: {technique: tool_operation, action: wait, message: look}
    behavior: human_contact
  - id: back
    plan: {technique: user_defined, goal: {joints: [0, 0, 0, 0, 0, 0]}}
    behavior: robot_trajectory_non_restrictive
