# 'grip' is not a tool action
version: 1
name: t
segments:
  - id: s1
    plan: {technique: tool_operation, action: grip, width: 0.02}
    behavior: robot_trajectory_restrictive
