# joint 5 beyond its stroke end at home
version: 1
name: t
units: {angles: deg}
robot: {home: [0, 0, 0, 0, 120, 0]}
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0, 30, 60, 0, 60, 0]}}
    behavior: limited_time_stop
