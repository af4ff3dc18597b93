//! Robot models and kinematics (see the robot-model issue).
