# the plan does not say which technique
version: 1
name: t
segments:
  - id: s1
    plan: {goal: {joints: [0, 0, 0, 0, 0, 0]}}
    behavior: limited_time_stop
