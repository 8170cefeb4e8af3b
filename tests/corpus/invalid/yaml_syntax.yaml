# an unclosed bracket
version: 1
name: t
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0, 0, 0}
    behavior: limited_time_stop
