# the occupancy volume file does not exist
version: 1
name: t
segments:
  - id: s1
    plan: {technique: human_occupancy_volumes, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}, volumes: hov/volumes.yaml}
    behavior: limited_time_stop
