// The kinematic simulator: the true state of the youBot (arm joints, wheels, base pose) and its
// time, advanced by step(). The HAL implementations (sim_arm.hpp, sim_base.hpp,
// sim_range_sensors.hpp) read and command it; the lockstep clock (lockstep_clock.hpp) steps it.
//
// World frame: z up, floor z = 0. base_link is at (x, y, model.base_link_height), rotated by theta
// about z. theta is integrated continuously (not wrapped).
//
// step() is deterministic, allocation-free and noexcept: it runs inside the RT loop's lockstep
// tests.
#pragma once

#include <cstdint>

#include "orbit/control/robot_model.hpp"
#include "orbit/sim/scene.hpp"
#include "orbit/sim/sim_config.hpp"

namespace orbit::sim {

// One velocity-commanded axis (an arm joint or a wheel) through dt:
//   1. first-order lag towards cmd with time constant tau, discretised exactly for a command held
//      constant over dt: v_lag = v0 + (cmd - v0)(1 - e^{-dt/tau});
//   2. |v| <= v_max;  3. |v - v0| <= a_max dt.
// Returns the position increment. While neither limit acts it is the exact integral of the lag,
// cmd dt - (cmd - v0) tau (1 - e^{-dt/tau}); when a limit acts the velocity is piecewise linear
// in reality and the trapezoid 0.5 (v0 + v) dt is used (exact for a pure acceleration ramp or a
// held saturation). tau = 0 means no lag. v is updated in place.
double advance_axis(double& v, double cmd, double dt, double tau, double v_max,
                    double a_max) noexcept;

// Planar rigid-body motion under a body twist (vx, vy, wz) held constant for dt, in closed form:
// the arc for wz != 0, the line for wz = 0 (with a series near wz dt = 0, so there is no
// cancellation and no jump between the two).
control::BasePose integrate_planar_twist(const control::BasePose& pose,
                                         const control::BaseTwist& twist, double dt) noexcept;

class Simulator {
 public:
  // Validates the config (time constants >= 0, limits > 0, sensor sizes within the HAL maxima)
  // and throws std::invalid_argument naming the bad field: init time only.
  explicit Simulator(const control::RobotModel& model, const SimConfig& config = {},
                     const Scene& scene = {});

  // Advances the state and time by dt_ns (> 0; otherwise nothing happens).
  void step(std::int64_t dt_ns) noexcept;
  std::int64_t time_ns() const noexcept { return time_ns_; }

  // Commands, held until changed (the drives' velocity mode). Non-finite entries are replaced by
  // 0 (the HAL layer rejects them before they get here).
  void set_arm_command(const control::ArmVector& qd) noexcept;
  // Twist of base_link in its own frame; turned into wheel commands by the mecanum inverse map.
  void set_base_command(const control::BaseTwist& twist) noexcept;
  void set_wheel_command(const control::WheelVector& w) noexcept;

  // Fault hook: a frozen joint (a jammed gearbox) holds its position with velocity 0 whatever it
  // is commanded; unfreezing lets it move again from rest.
  void freeze_joint(int joint, bool frozen) noexcept;
  bool joint_frozen(int joint) const noexcept;

  // True state.
  const control::ArmVector& q() const noexcept { return q_; }
  const control::ArmVector& qd() const noexcept { return qd_; }
  const control::ArmVector& arm_command() const noexcept { return arm_cmd_; }
  const control::WheelVector& wheel_angle() const noexcept { return wheel_angle_; }
  const control::WheelVector& wheel_velocity() const noexcept { return wheel_vel_; }
  const control::WheelVector& wheel_command() const noexcept { return wheel_cmd_; }
  const control::BasePose& base_pose() const noexcept { return pose_; }
  // Twist of base_link in its own frame, from the wheel velocities (mecanum forward map).
  control::BaseTwist base_twist() const noexcept;
  // base_link in the world: translation (x, y, base_link_height), rotation theta about z.
  Eigen::Isometry3d base_in_world() const noexcept;

  const control::RobotModel& model() const noexcept { return model_; }
  const SimConfig& config() const noexcept { return config_; }
  const Scene& scene() const noexcept { return scene_; }
  Scene& scene() noexcept { return scene_; }

  // Set-up helpers (tests, scenarios): teleport the state, velocities to 0, commands kept.
  void set_arm_position(const control::ArmVector& q) noexcept;  // clamped into the limits
  void set_base_pose(const control::BasePose& pose) noexcept;

 private:
  control::RobotModel model_;
  SimConfig config_;
  Scene scene_;
  std::int64_t time_ns_ = 0;

  control::ArmVector q_ = control::ArmVector::Zero();
  control::ArmVector qd_ = control::ArmVector::Zero();
  control::ArmVector arm_cmd_ = control::ArmVector::Zero();
  std::array<bool, control::kArmJoints> frozen_{};

  control::WheelVector wheel_angle_ = control::WheelVector::Zero();
  control::WheelVector wheel_vel_ = control::WheelVector::Zero();
  control::WheelVector wheel_cmd_ = control::WheelVector::Zero();
  control::BasePose pose_{};
};

}  // namespace orbit::sim
