// The youBot arm typed in by hand from /work/shared/reference/youbot-facts.md section 1 (and the
// wrist camera mount chosen in config/youbot.urdf), so that control/ tests need neither the URDF
// loader nor firmware/. The KDL test reads config/youbot.urdf itself, so it also checks that this
// table and the URDF agree.
#pragma once

#include <numbers>

#include "orbit/control/robot_model.hpp"

namespace orbit::control::test {

inline double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

inline Eigen::Isometry3d origin(double x, double y, double z, double roll, double pitch,
                                double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  // URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z.
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

inline ArmJointModel joint(const Eigen::Isometry3d& o, const Eigen::Vector3d& axis, double lower,
                           double upper, double effort) {
  ArmJointModel j;
  j.origin = o;
  j.axis = axis;
  j.lower = lower;
  j.upper = upper;
  j.max_velocity = std::numbers::pi / 2.0;
  j.max_effort = effort;
  return j;
}

inline ArmModel youbot_arm_model() {
  const Eigen::Vector3d z_neg = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  ArmModel arm;
  arm.base_to_link0 = origin(0.143, 0.0, 0.046, 0, 0, 0);
  arm.joints[0] = joint(origin(0.024, 0, 0.096, 0, 0, deg(170)), z_neg, 0.0, 5.8992, 9.5);
  arm.joints[1] = joint(origin(0.033, 0, 0.019, 0, deg(-65), 0), y, 0.0, 2.7053, 9.5);
  arm.joints[2] = joint(origin(0, 0, 0.155, 0, deg(146), 0), y, -5.1836, 0.0, 6.0);
  arm.joints[3] = joint(origin(0, 0, 0.135, 0, deg(-102.5), 0), y, 0.0, 3.5779, 2.0);
  arm.joints[4] = joint(origin(-0.002, 0, 0.130, 0, 0, deg(167.5)), z_neg, 0.0, 5.8469, 1.0);
  arm.link5_to_palm = Eigen::Isometry3d::Identity();
  arm.link5_to_camera = origin(-0.045, 0, 0.05, 0, -std::numbers::pi / 2.0, 0);
  return arm;
}

// Arm stretched forward, gripper looking along base x (the pose that defines the camera roll).
inline ArmVector forward_pose() {
  ArmVector q;
  q << deg(170), deg(65 + 90), deg(-146), deg(102.5), deg(167.5);
  return q;
}

}  // namespace orbit::control::test
