# a list where the task mapping belongs
- version: 1
- name: t
