# widths are in metres, not millimetres
version: 1
name: t
segments:
  - id: s1
    plan: {technique: tool_operation, action: open, width: 60}
    behavior: robot_trajectory_restrictive
