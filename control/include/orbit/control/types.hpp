// Fixed sizes and vector types shared by every part of the controller.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace orbit::control {

inline constexpr int kArmJoints = 5;  // youBot arm: arm_joint_1..5
inline constexpr int kBaseDofs = 3;   // holonomic base: vx, vy, wz in the base frame
inline constexpr int kDofs = kArmJoints + kBaseDofs;
inline constexpr int kWheels = 4;  // LF, RF, LB, RB (youbot_driver slave order)

using ArmVector = Eigen::Matrix<double, kArmJoints, 1>;
using ControlVector = Eigen::Matrix<double, kDofs, 1>;  // u = (qd1..qd5, vx, vy, wz)
using WheelVector = Eigen::Matrix<double, kWheels, 1>;  // wheel angular speeds, rad/s
using BaseTwist = Eigen::Vector3d;                      // (vx, vy, wz), base frame
using Twist = Eigen::Matrix<double, 6, 1>;              // (v, w): linear first, then angular
using ArmJacobian = Eigen::Matrix<double, 6, kArmJoints>;
using WholeBodyJacobian = Eigen::Matrix<double, 6, kDofs>;

// Planar pose of base_link in the world: x, y on the floor plane, theta about world z.
struct BasePose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

}  // namespace orbit::control
