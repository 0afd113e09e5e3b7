// The robot model the simulator tests run on: config/youbot.urdf through the firmware loader (so
// the tests exercise the real description), with the mecanum parameters that the loader leaves
// to orbitd.yaml typed in from the facts sheet section 2 (youbot_driver: r, lx, ly).
#pragma once

#include <numbers>
#include <string>

#include "orbit/control/robot_model.hpp"
#include "orbit/fw/robot_description.hpp"
#include "orbit/sim/sim_config.hpp"

namespace orbit::sim::test {

inline const control::RobotModel& youbot_model() {
  static const control::RobotModel model = [] {
    control::RobotModel m =
        fw::load_robot_model(std::string(ORBIT_SOURCE_DIR) + "/config/youbot.urdf");
    m.base.wheel_radius = 0.0475;
    m.base.lx = 0.235;
    m.base.ly = 0.15;
    return m;
  }();
  return model;
}

inline double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

// Arm stretched forward, the camera looking along base x (config/youbot.urdf's reference pose).
inline control::ArmVector forward_pose() {
  control::ArmVector q;
  q << deg(170), deg(65 + 90), deg(-146), deg(102.5), deg(167.5);
  return q;
}

// No lag, no acceleration limits: the ideal velocity-controlled robot, for integration tests.
inline SimConfig ideal_config() {
  SimConfig c;
  c.arm_lag_tau = 0.0;
  c.arm_max_acceleration.fill(kSimInf);
  c.wheel_lag_tau = 0.0;
  c.wheel_max_acceleration = kSimInf;
  return c;
}

}  // namespace orbit::sim::test
