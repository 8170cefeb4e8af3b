# the parent's angles are radians, this file says degrees
version: 1
name: t
extends: _support/parent_rad.yaml
units: {angles: deg}
