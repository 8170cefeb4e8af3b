# 'cuboid' is called 'box'
version: 1
name: t
scene:
  obstacles:
    - {name: table, kind: cuboid, size: [1, 1, 0.04]}
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: limited_time_stop
