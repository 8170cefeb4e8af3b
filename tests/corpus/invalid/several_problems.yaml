# every problem of a file's schema is reported at once
version: 1
name: t
defaults: {planner: RRTStar, planning_time: -1}
segments:
  - id: s1
    plan: {technique: user_defined, goal: {joints: [0, 0.5, 0.5, 0, 0.5, 0]}, velocity_scale: 0}
    behavior: limited_time_stp
  - id: s2
    plan: {technique: tool_operation, action: wait, widht: 0.02}
    behavior: human_contact
