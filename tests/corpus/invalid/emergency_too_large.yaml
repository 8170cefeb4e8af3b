# the fail-safe distance must be below the reaction distance
version: 1
name: t
defaults: {emergency_distance: 0.2}
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: limited_time_stop
