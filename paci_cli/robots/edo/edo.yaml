# The Comau e.DO as paci uses it. Limits and their sources: paci_cli/robots/edo/model.py and
# docs/robots.md. Units: SI (m, s, rad).
name: edo
urdf: edo.urdf
tool_frame: tcp
joints: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6]
home: [0, 0, 0, 0, 0, 0]
# 45.6 deg/s^2 (J1-J3) and 67.2 deg/s^2 (J4-J6): full speed within $MTR_ACC_TIME = 0.5 s.
acceleration_limits: [0.795870139, 0.795870139, 0.795870139, 1.172861257, 1.172861257, 1.172861257]
gripper: {min_width: 0.0, max_width: 0.08, speed: 0.04}
# Closed-form IK (paci_cli/kin/ik_edo.py): all eight branches, exact.
analytic_ik: edo
