# this file extends a file that extends this one
version: 1
name: cycle-a
extends: _support/cycle_b.yaml
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: limited_time_stop
