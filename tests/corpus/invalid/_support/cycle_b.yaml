version: 1
name: cycle-b
extends: ../extends_cycle.yaml
