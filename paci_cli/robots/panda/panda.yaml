# The Franka Emika Panda with the Franka Hand, as example-robot-data 6.0.0 ships it
# (panda.urdf, panda.srdf and the collision meshes unmodified; LICENSE: Apache-2.0).
# Units: SI (m, s, rad). Sources of the numbers: docs/robots.md.
name: panda
urdf: panda.urdf
srdf: panda.srdf
package_dirs: ["."]
tool_frame: panda_hand_tcp
joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
# The SRDF's "default" group state.
home: [0, -0.785398, 0, -2.35619, 0, 1.5707, 0.785398]
# Franka's published joint acceleration limits [rad/s^2].
acceleration_limits: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
# Width = 2 x panda_finger_joint1 (panda_finger_joint2 mimics it); 0-80 mm; 0.05 m/s.
gripper: {min_width: 0.0, max_width: 0.08, speed: 0.05, joints: [panda_finger_joint1], joint_per_width: 0.5}
collision: convex
