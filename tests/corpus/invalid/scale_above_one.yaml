# scaling factors lie in (0, 1]
version: 1
name: t
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}, velocity_scale: 1.5}
    behavior: limited_time_stop
