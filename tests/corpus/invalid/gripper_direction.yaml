# a close that would open the gripper: it is 28 mm wide after grip, and 40 mm is wider
version: 1
name: t
segments:
  - id: grip
    plan: {technique: tool_operation, action: close, width: 0.028}
    behavior: robot_trajectory_restrictive
  - id: grip-harder
    plan: {technique: tool_operation, action: close, width: 0.04}
    behavior: robot_trajectory_restrictive
