# a wait takes no width
version: 1
name: t
segments:
  - id: s1
    plan: {technique: tool_operation, action: wait, width: 0.02}
    behavior: human_contact
