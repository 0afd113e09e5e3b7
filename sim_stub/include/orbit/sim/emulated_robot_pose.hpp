// The emulated robot's true state, read from a TmclEmulator's motors: what the emulated sensors
// (laser, wrist depth) must see the scene from.
//
// Arm: q_j from joint motor j's TRUE position (EmulatedMotor::true_ticks, before any encoder zero
// offset: an uncalibrated arm is still where its shafts are), converted with
// hal::youbot::ticks_to_angle, the function YoubotCanArm uses (unrounded: the conversion is affine
// in the ticks). Base: the wheels' angle increments since the previous step through the mecanum
// forward map (control::mecanum_base_twist), rotated at the mid-step heading: YoubotCanBase's
// odometry, but on the true wheel angles and at the step rate the caller chooses (a fixed 2 ms in
// orbit-drive-emu, plus one step before each sensor event). A wheel that is not emulated counts
// as standing still; without arm modules q stays at the configured pose.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "orbit/control/robot_model.hpp"
#include "orbit/control/types.hpp"
#include "orbit/hal/can/youbot_units.hpp"
#include "orbit/sim/tmcl_emulator.hpp"

namespace orbit::sim {

class EmulatedRobotPose {
 public:
  // base_start: the world pose of base_link now (the odometry's origin). model: the mecanum
  // parameters and base_link_height. q_default: the arm's angles when no arm module is emulated.
  EmulatedRobotPose(TmclEmulator& emulator, const control::MecanumModel& mecanum,
                    double base_link_height, const control::BasePose& base_start,
                    const control::ArmVector& q_default) noexcept;

  // Advances the emulator's motors to now_ns (TmclEmulator::advance_to: a time before its present
  // is ignored) and integrates the base over the wheel increments since the previous step.
  // Idempotent for an unchanged now_ns.
  void step(std::int64_t now_ns) noexcept;

  const control::BasePose& base() const noexcept { return base_; }
  const control::ArmVector& q() const noexcept { return q_; }
  // base_link in the world: (x, y, base_link_height), yaw theta.
  Eigen::Isometry3d base_in_world() const noexcept;
  std::int64_t last_step_ns() const noexcept { return last_ns_; }
  std::uint64_t steps() const noexcept { return steps_; }

 private:
  void read_wheels(control::WheelVector& angle) const noexcept;
  void read_arm() noexcept;

  TmclEmulator& emu_;
  control::MecanumModel mecanum_;
  double base_link_height_ = 0.0;
  control::BasePose base_;
  control::ArmVector q_;
  control::WheelVector wheel_angle_ = control::WheelVector::Zero();
  std::int64_t last_ns_ = 0;
  std::uint64_t steps_ = 0;
};

// Joint or wheel angle (rad) of a motor's true position in ticks: hal::youbot::ticks_to_angle
// extended affinely to fractional ticks.
double true_angle(const hal::youbot::DriveUnits& units, double true_ticks) noexcept;

}  // namespace orbit::sim
