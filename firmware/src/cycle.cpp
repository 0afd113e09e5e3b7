#include "orbit/fw/cycle.hpp"

#include <chrono>
#include <cmath>

#include "orbit/control/configuration_check.hpp"
#include "orbit/control/task_rows.hpp"

namespace orbit::fw {

namespace {

std::int64_t wall_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

Cycle::Cycle(const control::RobotModel& model, const control::ControllerParams& params,
             CycleDevices devices, const CycleOptions& options) noexcept
    : model_(model),
      params_(params),
      dev_(devices),
      options_(options),
      controller_(model_, params_) {}

bool Cycle::start() noexcept {
  if (dev_.arm.enable(true) != hal::IoResult::ok || dev_.base.enable(true) != hal::IoResult::ok) {
    return false;
  }
  sample();
  if (!arm_fresh_ || !base_fresh_) {
    return false;
  }
  estimate();
  input_.mode = control::ControlMode::orbit;
  controller_.reset(state_, input_);
  u_.setZero();
  u_prev_.setZero();
  cycle_ = 0;
  return true;
}

void Cycle::stop() noexcept {
  dev_.arm.write_velocity({});
  dev_.base.write_twist(0.0, 0.0, 0.0);
  dev_.arm.enable(false);
  dev_.base.enable(false);
}

void Cycle::sample() noexcept {
  arm_fresh_ = dev_.arm.read(arm_fb_) == hal::IoResult::ok && arm_fb_.fresh;
  base_fresh_ = dev_.base.read(base_fb_) == hal::IoResult::ok && base_fb_.fresh;
  scan_fresh_ = dev_.scanner.read(scan_) == hal::IoResult::ok;
  dev_.wrist.read(wrist_);  // the object estimator (range sensing issue) consumes it
}

void Cycle::estimate() noexcept {
  // Stale feedback keeps the previous estimate (DESIGN §5: reuse last feedback, count it).
  if (arm_fresh_) {
    for (int i = 0; i < control::kArmJoints; ++i) {
      state_.q(i) = arm_fb_.position[static_cast<std::size_t>(i)];
    }
  }
  if (base_fresh_) {
    state_.base = {base_fb_.x, base_fb_.y, base_fb_.theta};
  }
  if (scan_fresh_) {
    // Obstacle points are world-fixed: a scan stays valid as the base moves on.
    scan_to_obstacles(scan_, model_, state_.base, obstacles_);
  }
}

bool Cycle::near_known_obstacle(const Eigen::Vector2d& p_w) const noexcept {
  // A scanner point on a mapped obstacle's surface adds a near-copy of that obstacle's row: a
  // nearly parallel constraint that only makes the QP degenerate.
  constexpr double kSameSurface = 0.05;  // m
  for (int i = 0; i < options_.known_obstacle_count; ++i) {
    const control::CircleObstacle& k = options_.known_obstacles[static_cast<std::size_t>(i)];
    if ((p_w - k.p_w).norm() < k.radius + kSameSurface) {
      return true;
    }
  }
  return control::polygon_signed_distance(options_.object_footprint, p_w).distance < kSameSurface &&
         options_.object_footprint.count >= 3;
}

void Cycle::control() noexcept {
  const OperatorInput cmd = dev_.operator_source.read(dev_.clock.now_ns());
  record_.command = cmd;
  input_.mode = cmd.mode;
  input_.orbit = cmd.orbit;
  input_.pan = cmd.pan;
  if (cmd.set_r_d) {
    controller_.orbit().set_r_d(cmd.r_d);
  }
  input_.pivot_w = options_.pivot_w;
  input_.pivot_valid = options_.pivot_known;
  input_.object_footprint = options_.object_footprint;
  int n = 0;
  for (int i = 0; i < options_.known_obstacle_count && n < control::kMaxObstacles; ++i) {
    input_.obstacles[static_cast<std::size_t>(n++)] =
        options_.known_obstacles[static_cast<std::size_t>(i)];
  }
  for (int i = 0; i < obstacles_.count && n < control::kMaxObstacles; ++i) {
    input_.obstacles[static_cast<std::size_t>(n++)] =
        obstacles_.points[static_cast<std::size_t>(i)];
  }
  input_.obstacle_count = n;
  const control::ControlOutput& out = controller_.step(state_, input_);
  u_ = out.u;
}

void Cycle::brake(control::ControlVector& u) const noexcept {
  control::ControlVector a_max;
  a_max << params_.arm_acceleration_limit, params_.base_acceleration_limit;
  for (int i = 0; i < control::kDofs; ++i) {
    const double step = a_max(i) * params_.period;
    u(i) = u_prev_(i) > 0.0 ? std::max(0.0, u_prev_(i) - step) : std::min(0.0, u_prev_(i) + step);
  }
}

void Cycle::supervise() noexcept {
  stop_reasons_ = kStopNone;
  if (!record_.command.engaged) {
    stop_reasons_ |= kStopOperator;
  }
  if (!arm_fresh_ || !base_fresh_) {
    stop_reasons_ |= kStopFeedback;
  }
  const auto q_check =
      control::check_arm_configuration(model_.arm, state_.q, options_.configuration_tolerance);
  if (!q_check.ok() || !control::base_pose_valid(state_.base)) {
    stop_reasons_ |= kStopConfiguration;
  }
  if (controller_.step_output().fallback || !u_.allFinite()) {
    stop_reasons_ |= kStopController;
  }
  if (stop_reasons_ != kStopNone) {
    brake(u_);
    controller_.set_applied_command(u_);
  }
}

void Cycle::actuate() noexcept {
  std::array<double, hal::kArmJointCount> qd{};
  for (int i = 0; i < control::kArmJoints; ++i) {
    qd[static_cast<std::size_t>(i)] = u_(i);
  }
  dev_.arm.write_velocity(qd);
  dev_.base.write_twist(u_(control::kArmJoints), u_(control::kArmJoints + 1),
                        u_(control::kArmJoints + 2));
  u_prev_ = u_;
}

void Cycle::fill_record() noexcept {
  const control::KinematicState& ks = controller_.kinematics();
  record_.cycle = cycle_;
  record_.state = state_;
  record_.control = controller_.step_output();
  record_.u = u_;
  record_.stop_reasons = stop_reasons_;
  record_.pivot_w = options_.pivot_w;
  record_.camera_altitude = ks.T_w_e.translation().z();
  record_.view_error = control::view_error(ks, options_.pivot_w);
  record_.roll_error = ks.T_w_e.linear().col(1).z();
  record_.r = (options_.pivot_w - ks.T_w_e.translation()).norm();
  record_.obstacle_count = obstacles_.count;
}

void Cycle::step() noexcept {
  record_.t_ns = dev_.clock.now_ns();
  std::int64_t t0 = wall_ns();
  auto lap = [&](Phase phase) {
    const std::int64_t t1 = wall_ns();
    record_.phase_ns[static_cast<std::size_t>(phase)] = t1 - t0;
    t0 = t1;
  };
  sample();
  lap(Phase::sample);
  estimate();
  lap(Phase::estimate);
  control();
  lap(Phase::control);
  supervise();
  lap(Phase::supervise);
  actuate();
  lap(Phase::actuate);
  fill_record();
  lap(Phase::record);
  ++cycle_;
}

}  // namespace orbit::fw
