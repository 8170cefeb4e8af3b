# no solution reaching P within the joint limits has its elbow down
version: 1
name: t
units: {angles: deg}
scene:
  locations:
    P: {xyz: [0.30, -0.20, 0.05], rpy: [180, 0, 0], branch: {elbow: down}}
segments:
  - id: to-P
    plan: {technique: user_defined, goal: {location: P}}
    behavior: limited_time_stop
