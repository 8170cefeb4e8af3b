# joint 2 of the e.DO stops at 99 degrees
version: 1
name: t
units: {angles: deg}
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0, 105, 0, 0, 0, 0]}}
    behavior: limited_time_stop
