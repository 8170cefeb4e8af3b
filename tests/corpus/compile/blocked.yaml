# A post stands between two work poses: the direct joint motion collides, the planner goes
# around it. Used by the compiler tests and the benchmark (path length vs straight line).
version: 1
name: blocked
units: {angles: deg}
scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
    - {name: post, kind: cylinder, radius: 0.04, length: 0.5, pose: {xyz: [0.40, 0.0, 0.25]}}
defaults: {planner: RRTConnect, planning_budget: 20000}
segments:
  - id: to-left
    plan: {technique: user_defined, goal: {joints: [-45, 55, 60, 0, 65, 0]}}
    behavior: limited_time_stop
  - id: across
    plan: {technique: user_defined, goal: {joints: [45, 55, 60, 0, 65, 0]}}
    behavior: limited_time_stop
  - id: back
    plan: {technique: user_defined, goal: {joints: [-45, 55, 60, 0, 65, 0]}, planner: BITstar, planning_budget: 5000}
    behavior: limited_time_stop
