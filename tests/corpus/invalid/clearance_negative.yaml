# R >= t: a stopped robot would sit inside the inflated obstacle
version: 1
name: t
defaults: {reaction_distance: 0.10, inflation_radius: 0.12}
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: limited_time_stop
