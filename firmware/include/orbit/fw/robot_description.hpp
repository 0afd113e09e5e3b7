// Init-time loader of the robot description (config/youbot.urdf) into control::RobotModel.
//
// Uses urdfdom; allocates and throws, so it runs before the real-time loop only (DESIGN section 3).
// It checks the kinematic structure the controller assumes and refuses anything else with a
// ConfigError "file:line: element: what is wrong":
//   base_link -(fixed)-> arm_link_0 -(arm_joint_1..5, revolute)-> arm_link_5,
//   arm_link_5 -(fixed)-> gripper_palm_link and -(fixed)-> wrist_camera,
//   base_link -(fixed)-> base_laser_front_link,
//   base_link -(continuous)-> wheel_link_{fl,fr,bl,br} with cylinder collisions,
//   a <box> collision on base_link centred on it (the footprint).
// Each arm joint needs finite limits with lower < upper, a positive finite velocity limit, a
// non-negative finite effort and a unit axis (|‖axis‖ - 1| <= 1e-6; it is then normalised).
//
// What it fills: RobotModel::arm (all of it), footprint, base_to_laser, base_link_height
// (= -z of the wheel joints + the wheel collision radius; all four wheels must agree, and so must
// base_footprint_joint if base_footprint is base_link's parent).
// What it does NOT fill: RobotModel::base (MecanumModel) stays all zero. The mecanum parameters
// are youbot_driver's (r, lx, ly), not the URDF's wheel positions, and come from orbitd.yaml
// (RobotConfig::mecanum); the caller copies them in.
#pragma once

#include <string>

#include "orbit/control/robot_model.hpp"
#include "orbit/fw/config_error.hpp"

namespace orbit::fw {

// Reads and checks the URDF file at urdf_path. Throws ConfigError.
control::RobotModel load_robot_model(const std::string& urdf_path);

// The same for URDF text already in memory; source_name is used in the messages in place of a
// file name.
control::RobotModel parse_robot_model(const std::string& urdf_xml, const std::string& source_name);

}  // namespace orbit::fw
