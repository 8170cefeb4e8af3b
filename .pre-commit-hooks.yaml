# Use paci as a pre-commit hook in a cell's repository:
#   - repo: <this repository>
#     rev: <tag>
#     hooks: [{id: paci-validate, files: '^tasks/.*\.ya?ml$'}]
- id: paci-validate
  name: paci validate
  description: Check paci task files (schema, references, limits, reachability, collisions).
  entry: paci validate
  language: python
  files: '\.ya?ml$'
  types: [yaml]
