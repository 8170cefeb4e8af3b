# 'velocity_scaling' instead of 'velocity_scale'
version: 1
name: typo
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}, velocity_scaling: 0.5}
    behavior: limited_time_stop
