# The smallest useful task: one joint-space move with the built-in e.DO.
version: 1
name: minimal
segments:
  - id: reach
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: {kind: limited_time_stop, reaction_distance: 0.28}   # stops short at full speed
