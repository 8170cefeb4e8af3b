# open needs a width
version: 1
name: t
segments:
  - id: s1
    plan: {technique: tool_operation, action: open}
    behavior: robot_trajectory_restrictive
