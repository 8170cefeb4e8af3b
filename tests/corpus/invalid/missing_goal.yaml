# a user_defined segment needs a goal
version: 1
name: t
segments:
  - id: s1
    plan: {technique: user_defined, planner: RRT}
    behavior: limited_time_stop
