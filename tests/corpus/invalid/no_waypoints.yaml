# a relevant trajectory needs waypoints
version: 1
name: t
segments:
  - id: s1
    plan: {technique: relevant_trajectory, waypoints: []}
    behavior: robot_trajectory_restrictive
