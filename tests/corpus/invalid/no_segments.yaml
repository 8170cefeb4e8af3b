# a task needs at least one segment
version: 1
name: t
segments: []
