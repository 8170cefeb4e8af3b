# planner names are case-sensitive
version: 1
name: t
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}, planner: RRTconnect}
    behavior: limited_time_stop
