// Constant robot parameters (the "Model" of a Model/Workspace split, DESIGN §3).
// Filled once at init from config/youbot.urdf (firmware's loader); plain data, no heap.
#pragma once

#include <array>

#include "orbit/control/types.hpp"

namespace orbit::control {

// One revolute arm joint: its origin in the parent link frame, its unit axis in its own frame,
// and the limits from the URDF.
struct ArmJointModel {
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0.0;         // rad
  double upper = 0.0;         // rad
  double max_velocity = 0.0;  // rad/s
  double max_effort = 0.0;    // N m
};

struct ArmModel {
  Eigen::Isometry3d base_to_link0 = Eigen::Isometry3d::Identity();  // arm_link_0 in base_link
  std::array<ArmJointModel, kArmJoints> joints{};                   // arm_joint_1..5
  Eigen::Isometry3d link5_to_palm = Eigen::Isometry3d::Identity();  // gripper_palm_link
  Eigen::Isometry3d link5_to_camera =
      Eigen::Isometry3d::Identity();  // wrist_camera; x = optical axis
};

// Mecanum base, youbot_driver's FourSwedishWheelOmniBaseKinematic parameters.
struct MecanumModel {
  double wheel_radius = 0.0;  // m
  double lx = 0.0;            // half the front-rear wheel distance, m
  double ly = 0.0;            // half the left-right wheel distance, m
};

// The base footprint as a rectangle centred on base_link (for obstacle distance rows).
struct BaseFootprint {
  double length = 0.0;  // along base x, m
  double width = 0.0;   // along base y, m
};

struct RobotModel {
  ArmModel arm;
  MecanumModel base;
  BaseFootprint footprint;
  Eigen::Isometry3d base_to_laser = Eigen::Isometry3d::Identity();  // base_laser_front_link
  double base_link_height = 0.0;  // height of base_link above the floor, m (from the wheels)
};

}  // namespace orbit::control
