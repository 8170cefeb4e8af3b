# paci occupancy volumes (docs/hov.md): voxels [i, j, k, probability, mean dwell s]
version: 1
kind: voxels
voxel: 0.04
origin: [-2.0, -2.0, -2.0]
thresholds: [0.1, 0.3]
samples: 300
traces: 5
window: [7.779999999999999, 13.78]
voxels:
  - [55, 49, 53, 0.15, 0.281]
  - [55, 49, 54, 0.013333, 0.1]
  - [55, 50, 53, 0.02, 0.12]
  - [56, 48, 53, 0.146667, 0.293]
  - [56, 48, 54, 0.01, 0.1]
  - [56, 49, 52, 0.1, 0.231]
episodes:
  - "0:0.1-2.4,3-4.2 3:1-1.5"
  - "1:0-0.3"
  - "2:0.5-0.7 4:2-2.1"
  - "0:0.2-2.4"
  - ""
  - "3:0-6"
