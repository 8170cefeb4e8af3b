# yaml-language-server: $schema=../../schemas/task.schema.json
#
# Customization A with a parts tray on a stand between A and C: the direct joint motion of
# transfer-A-C runs through it, so the compiler plans that segment with OMPL (RRTConnect)
# instead of taking the straight line. The benchmarks compile this task besides A and B
# (docs/benchmarks.md); the other segments are A's.
version: 1
name: customization-a-blocked
extends: ../../examples/customization_a.yaml

scene:
  obstacles:
    - {name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {xyz: [0.25, 0, -0.02]}}
    - {name: operator_torso, kind: capsule, radius: 0.18, length: 0.5, pose: {xyz: [1.0, 0, 0.45]}}
    - {name: operator_head, kind: sphere, radius: 0.12, pose: {xyz: [1.0, 0, 0.95]}}
    # The stand of a parts tray, across the straight path from A to C.
    - {name: tray_stand, kind: box, size: [0.05, 0.05, 0.17], pose: {xyz: [0.37, -0.12, 0.085]}}
