version: 1
kind: boxes
thresholds: [0.1, 0.5]
boxes:
  - {min: [0.3, -0.1, 0.0], max: [0.5, 0.1, 0.3], probability: 0.6, dwell: 1.5}
  - {min: [0.2, 0.2, 0.0], max: [0.3, 0.3, 0.2], probability: 0.2}
