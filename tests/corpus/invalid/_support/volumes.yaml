# occupancy volumes used by tests/corpus/valid/every_kind.yaml (docs/hov.md)
version: 1
kind: boxes
thresholds: [0.5]
boxes:
  - {min: [0.6, 0.5, 0.0], max: [0.7, 0.6, 0.2], probability: 0.8, dwell: 3.0}
