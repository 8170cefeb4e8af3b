# a wait must allow contact
version: 1
name: t
segments:
  - id: s1
    plan: {technique: tool_operation, action: wait}
    behavior: limited_time_stop
