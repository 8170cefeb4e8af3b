# ids are names without spaces
version: 1
name: t
segments:
  - id: 'pick up'
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: limited_time_stop
