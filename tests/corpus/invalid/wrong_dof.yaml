# the e.DO has six joints
version: 1
name: t
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0, 0.5, 0.5, 0, 0.5]}}
    behavior: limited_time_stop
