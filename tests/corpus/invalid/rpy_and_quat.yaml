# two orientations for one pose
version: 1
name: t
segments:
  - id: s1
    plan: {technique: user_defined, goal: {pose: {xyz: [0.35, 0, 0.1], rpy: [0, 3.14, 0], quat: [0, 1, 0, 0]}}}
    behavior: limited_time_stop
