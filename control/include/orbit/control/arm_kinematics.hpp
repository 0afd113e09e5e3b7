// Forward kinematics and the geometric Jacobian of the youBot arm.
#pragma once

#include <array>

#include "orbit/control/robot_model.hpp"

namespace orbit::control {

// Scratch results of one forward-kinematics pass (the "Workspace"; DESIGN §3).
// All poses are expressed in base_link.
struct ArmWorkspace {
  std::array<Eigen::Isometry3d, kArmJoints> link{};  // arm_link_1..5 in base_link
  std::array<Eigen::Vector3d, kArmJoints> axis{};    // joint i's unit axis in base_link
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
};

// Computes every link pose, joint axis, the palm and the camera pose for arm angles q.
void arm_forward_kinematics(const ArmModel& model, const ArmVector& q, ArmWorkspace& ws) noexcept;

// Geometric Jacobian (rows: linear velocity, then angular velocity, both in base_link) of the
// point p_base (given in base_link) rigidly attached to arm_link_5. Needs a prior
// arm_forward_kinematics on the same ws.
void arm_jacobian(const ArmWorkspace& ws, const Eigen::Vector3d& p_base, ArmJacobian& J) noexcept;

// Shorthand for the wrist camera frame origin.
void arm_camera_jacobian(const ArmWorkspace& ws, ArmJacobian& J) noexcept;

}  // namespace orbit::control
