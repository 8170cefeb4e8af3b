"""Kinematics, collision and planning: the only importer of pinocchio, coal, ompl, toppra."""
