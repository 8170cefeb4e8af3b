# yaml-language-server: $schema=../../schemas/task.schema.json
#
# The sensing example (docs/sensing.md): a short pick-and-place motion of the e.DO next to two
# operators seen by a body tracker. The recorded motion (operator.bag, operator-ros2/, and the
# same as operator.csv) has operator p0 reach across the transfer from A to C and stay, and
# operator p1 walk up to the table and leave again.
version: 1
name: sensing-example
description: Two motions of the e.DO beside two tracked operators (issue 19).
units: {angles: deg}

robot:
  model: edo
  home: [0, 0, 0, 0, 0, 0]

scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
  locations:
    A: {xyz: [0.30, -0.25, 0.03], rpy: [0, 180, -39.8]}
    C: {xyz: [0.30, 0.25, 0.06], rpy: [0, 180, 39.8]}

defaults:
  reaction_distance: 0.15
  inflation_radius: 0.10
  planner: RRTConnect
  planning_budget: 20000

segments:
  - id: approach-A
    plan: {technique: user_defined, goal: {location: A, offset: [0, 0, 0.10]}, velocity_scale: 0.5}
    behavior: limited_time_stop
  - id: transfer-A-C
    plan: {technique: user_defined, goal: {location: C, offset: [0, 0, 0.10]}}
    behavior: limited_time_stop
