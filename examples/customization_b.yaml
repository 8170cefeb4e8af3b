# yaml-language-server: $schema=../schemas/task.schema.json
#
# Customization B: the same product with its components in other places (paper §6, Fig. 6).
# Instead of reprogramming the task, this file extends customization A and states only what
# differs: the first component now comes from location D, and the second one stands elsewhere.
# Mappings merge key by key; a segment with an id from A replaces the fields it names.
version: 1
name: customization-b
description: Customization A with the first component taken from D and C moved.
extends: customization_a.yaml

scene:
  locations:
    C: {xyz: [0.38, 0.15, 0.06], rpy: [0, 180, 21.5]}     # the second component, moved

segments:
  - id: approach-A
    description: The first component now comes from D.
    plan: {technique: user_defined, goal: {location: D, offset: [0, 0, 0.10]}, velocity_scale: 0.5}
  - id: descend-A
    plan:
      technique: relevant_trajectory
      waypoints: [{location: D}]
      velocity_scale: 0.5
  - id: lift-A
    plan:
      technique: relevant_trajectory
      waypoints: [{location: D, offset: [0, 0, 0.10]}]
