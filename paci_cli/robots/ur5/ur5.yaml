# The Universal Robots UR5 (joint-limited, +-180 deg) as example-robot-data 6.0.0 ships it
# (ur5_joint_limited_robot.urdf as ur5.urdf, ur5.srdf and the collision meshes unmodified;
# upstream ros-industrial/universal_robot, BSD). Units: SI (m, s, rad). Sources: docs/robots.md.
name: ur5
urdf: ur5.urdf
srdf: ur5.srdf
package_dirs: ["."]
tool_frame: tool0
joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
home: [0, -1.5707963, 1.5707963, -1.5707963, -1.5707963, 0]
# UR publishes no per-joint acceleration; pi rad/s^2 is an assumption (docs/robots.md).
acceleration_limits: [3.14159, 3.14159, 3.14159, 3.14159, 3.14159, 3.14159]
# A parallel gripper the URDF does not model (no finger joints, no geometry): 0-85 mm, 0.1 m/s.
gripper: {min_width: 0.0, max_width: 0.085, speed: 0.1}
collision: convex
