# degrees written in a file whose angles are radians
version: 1
name: t
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0, 45, 90, 0, 45, 0]}}
    behavior: limited_time_stop
