// The youBot model and controller parameters the control/ row and controller tests share: the
// facts-sheet arm (test/control/youbot_test_model.hpp) plus the base and the altitude points.
#pragma once

#include "orbit/control/controller_params.hpp"
#include "orbit/control/robot_model.hpp"
#include "youbot_test_model.hpp"

namespace orbit::control::test {

inline RobotModel youbot_robot_model() {
  RobotModel m;
  m.arm = youbot_arm_model();
  m.base = {0.0475, 0.235, 0.15};  // youbot_driver r, lx, ly
  m.base_link_height = 0.0815;     // wheel joint z -0.034, wheel radius 0.0475
  m.footprint = {0.58, 0.38};
  return m;
}

inline ControllerParams youbot_controller_params() {
  ControllerParams p;
  p.q_weight << 1, 1, 1, 1, 1, 4, 4, 2;
  p.altitude_points[0] = youbot_arm_model().link5_to_camera.translation();
  p.altitude_points[1] = Eigen::Vector3d(0.0, 0.0, 0.09);  // fingertips
  p.altitude_point_count = 2;
  return p;
}

}  // namespace orbit::control::test
