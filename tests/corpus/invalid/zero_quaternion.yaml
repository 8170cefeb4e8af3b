# a zero quaternion is no orientation
version: 1
name: t
segments:
  - id: s1
    plan: {technique: user_defined, goal: {pose: {xyz: [0.35, 0, 0.1], quat: [0, 0, 0, 0]}}}
    behavior: limited_time_stop
