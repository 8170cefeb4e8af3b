# yaml-language-server: $schema=../../schemas/task.schema.json
#
# Customization A with the transfer from A to C planned around the operator's recorded
# presence (human occupancy volumes, docs/hov.md). volumes.yaml is built from trace00..04
# (`make hov-example`); trace05..09 are held out: `paci hov check` compares the predicted
# and simulated times of every candidate on them.
version: 1
name: customization-a-hov
extends: ../customization_a.yaml

segments:
  - id: transfer-A-C
    plan:
      technique: human_occupancy_volumes
      goal: {location: C, offset: [0, 0, 0.10]}
      volumes: volumes.yaml
    # a small cell: the robot reacts 10 cm from the operator, replans 6 cm clear of the forearm
    behavior: {kind: limited_time_stop, reaction_distance: 0.10, inflation_radius: 0.06}
