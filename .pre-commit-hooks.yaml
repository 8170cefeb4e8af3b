# paci as a pre-commit hook (https://pre-commit.com). In a cell's .pre-commit-config.yaml:
#
#   repos:
#     - repo: https://example.org/paci.git   # this repository
#       rev: v0.2.0                          # a release tag (see CHANGELOG.md)
#       hooks:
#         - id: paci-validate
#
# By default every staged YAML file is looked at and only task files are checked: a file
# whose top level has neither `segments:` nor `extends:` (a CI workflow, this config, a
# docker-compose file) is skipped by `--only-tasks`. Narrow it with `files:`, e.g.
# `files: ^tasks/`; to check every selected file as a task file, without the detection,
# set `args: []` next to such a `files:`. See docs/cli.md, "As a pre-commit hook".
- id: paci-validate
  name: paci validate
  description: Check paci task files (schema, references, limits, reachability, collisions).
  entry: paci validate
  args: [--only-tasks]
  language: python
  types: [yaml]
  minimum_pre_commit_version: "3.0.0"
