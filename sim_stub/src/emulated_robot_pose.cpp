#include "orbit/sim/emulated_robot_pose.hpp"

#include <cmath>

#include "orbit/control/mecanum.hpp"
#include "orbit/hal/can/youbot_bus_layout.hpp"
#include "orbit/hal/can/youbot_units.hpp"

namespace orbit::sim {

namespace youbot = hal::youbot;

double true_angle(const youbot::DriveUnits& units, double true_ticks) noexcept {
  // ticks_to_angle is affine in the ticks: a0 + t (a1 - a0) reproduces it exactly at integers.
  const double a0 = youbot::ticks_to_angle(units, 0);
  const double a1 = youbot::ticks_to_angle(units, 1);
  return a0 + true_ticks * (a1 - a0);
}

EmulatedRobotPose::EmulatedRobotPose(TmclEmulator& emulator, const control::MecanumModel& mecanum,
                                     double base_link_height, const control::BasePose& base_start,
                                     const control::ArmVector& q_default) noexcept
    : emu_(emulator),
      mecanum_(mecanum),
      base_link_height_(base_link_height),
      base_(base_start),
      q_(q_default),
      last_ns_(emulator.now_ns()) {
  read_wheels(wheel_angle_);
  read_arm();
}

void EmulatedRobotPose::read_wheels(control::WheelVector& angle) const noexcept {
  for (int i = 0; i < control::kWheels; ++i) {
    const std::uint8_t id = youbot::kWheelModuleIds[static_cast<std::size_t>(i)];
    angle[i] =
        emu_.emulated(id) ? true_angle(youbot::kWheelDriveUnits, emu_.motor(id).true_ticks()) : 0.0;
  }
}

void EmulatedRobotPose::read_arm() noexcept {
  for (int j = 0; j < control::kArmJoints; ++j) {
    const std::uint8_t id = youbot::kArmJointModuleIds[static_cast<std::size_t>(j)];
    if (emu_.emulated(id)) {
      q_[j] = true_angle(youbot::kArmDriveUnits[static_cast<std::size_t>(j)],
                         emu_.motor(id).true_ticks());
    }
  }
}

void EmulatedRobotPose::step(std::int64_t now_ns) noexcept {
  // Same thread as the server loop, which advances the motors on every wake-up anyway.
  emu_.advance_to(now_ns);
  control::WheelVector angle;
  read_wheels(angle);
  const control::WheelVector delta = angle - wheel_angle_;
  wheel_angle_ = angle;
  const control::BaseTwist d = control::mecanum_base_twist(mecanum_, delta);
  const double heading = base_.theta + 0.5 * d.z();
  base_.x += std::cos(heading) * d.x() - std::sin(heading) * d.y();
  base_.y += std::sin(heading) * d.x() + std::cos(heading) * d.y();
  base_.theta += d.z();
  read_arm();
  last_ns_ = emu_.now_ns();
  ++steps_;
}

Eigen::Isometry3d EmulatedRobotPose::base_in_world() const noexcept {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(base_.x, base_.y, base_link_height_);
  T.linear() = Eigen::AngleAxisd(base_.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace orbit::sim
