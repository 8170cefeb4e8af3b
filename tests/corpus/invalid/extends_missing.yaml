# the parent file does not exist
version: 1
name: t
extends: customization_z.yaml
