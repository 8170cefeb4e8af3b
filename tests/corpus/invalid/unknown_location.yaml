# location 'a' is defined as 'A'
version: 1
name: t
scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
  locations:
    A: {xyz: [0.30, -0.25, 0.03], rpy: [0, 3.14159265, -0.6946]}
segments:
  - id: s1
    plan: {technique: user_defined, goal: {location: a, offset: [0, 0, 0.1]}}
    behavior: limited_time_stop
