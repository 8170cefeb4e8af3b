# the start folds the arm into the table
version: 1
name: t
scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
  locations:
    A: {xyz: [0.30, -0.25, 0.03], rpy: [0, 3.14159265, -0.6946]}
segments:
  - id: s1
    plan: {technique: user_defined, start: {joints: [0, 1.7, 1.7, 0, 0, 0]}, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: limited_time_stop
