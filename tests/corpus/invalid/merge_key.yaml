# YAML merge keys are not supported
version: 1
name: t
base: &base {technique: user_defined}
segments:
  - id: s1
    plan: {<<: *base, goal: {joints: [0, 0, 0, 0, 0, 0]}}
    behavior: limited_time_stop
