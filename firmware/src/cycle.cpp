#include "orbit/fw/cycle.hpp"

#include <chrono>
#include <cmath>

#include "orbit/control/brake.hpp"
#include "orbit/control/configuration_check.hpp"
#include "orbit/control/task_rows.hpp"

namespace orbit::fw {

namespace {

std::int64_t wall_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool fresh_feedback(hal::IoResult r, bool fresh) noexcept {
  // A drive that reports a fault still reports where it is.
  return (r == hal::IoResult::ok || r == hal::IoResult::fault) && fresh;
}

}  // namespace

Cycle::Cycle(const control::RobotModel& model, const control::ControllerParams& params,
             CycleDevices devices, const CycleOptions& options) noexcept
    : model_(model),
      params_(params),
      dev_(devices),
      options_(options),
      controller_(model_, params_),
      estimator_(options.object_estimator),
      supervisor_(options.supervisor),
      scan_memory_(options.scan_memory) {}

bool Cycle::start() noexcept {
  if (dev_.arm.enable(true) != hal::IoResult::ok || dev_.base.enable(true) != hal::IoResult::ok) {
    return false;
  }
  sample();
  if (!arm_fresh_ || !base_fresh_) {
    return false;
  }
  estimator_.reset();
  scan_memory_.clear();
  camera_poses_.clear();
  estimate();
  input_.mode = control::ControlMode::orbit;
  controller_.reset(state_, input_);
  camera_poses_.push(dev_.clock.now_ns(), controller_.kinematics().T_w_e);
  u_.setZero();
  u_prev_.setZero();
  cycle_ = 0;
  // Range sensors get their timeout from the start, not from the epoch.
  last_usable_scan_ns_ = dev_.clock.now_ns();
  last_usable_wrist_ns_ = last_usable_scan_ns_;
  supervisor_.started();
  return true;
}

bool Cycle::stopped() const noexcept {
  return loop_.stop_requested && (supervisor_.state() == SupervisorState::idle ||
                                  supervisor_.state() == SupervisorState::fault);
}

void Cycle::stop() noexcept {
  dev_.arm.write_velocity({});
  dev_.base.write_twist(0.0, 0.0, 0.0);
  dev_.arm.enable(false);
  dev_.base.enable(false);
}

void Cycle::sample() noexcept {
  const hal::IoResult arm = dev_.arm.read(arm_fb_);
  const hal::IoResult base = dev_.base.read(base_fb_);
  arm_fresh_ = fresh_feedback(arm, arm_fb_.fresh);
  base_fresh_ = fresh_feedback(base, base_fb_.fresh);
  drive_faults_ = dev_.arm.status().faults | dev_.base.status().faults;
  drive_reported_fault_ = arm == hal::IoResult::fault || base == hal::IoResult::fault;
  scan_fresh_ = dev_.scanner.read(scan_) == hal::IoResult::ok && hal::well_formed(scan_);
  if (scan_fresh_) {
    last_usable_scan_ns_ = scan_.stamp_ns;
  }
  // A depth frame counts as a usable reading whether or not it saw the object confidently: the
  // sensor works, and the estimator's "object lost" judges the object. A frame whose numbers are
  // not numbers is no reading (the source rejects those; this is the last line).
  wrist_fresh_ = dev_.wrist.read(wrist_) == hal::IoResult::ok &&
                 wrist_.measurement.p_e.allFinite() && std::isfinite(wrist_.measurement.spread) &&
                 std::isfinite(wrist_.measurement.median_range);
  if (wrist_fresh_) {
    last_usable_wrist_ns_ = wrist_.stamp_ns;
  }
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
  const auto q_check =
      control::check_arm_configuration(model_.arm, state_.q, options_.configuration_tolerance);
  configuration_ok_ = q_check.ok() && control::base_pose_valid(state_.base);
  if (scan_fresh_) {
    // Obstacles are world-fixed: a scan stays valid as the base moves on.
    scan_memory_.integrate(scan_, model_, state_.base);
  }
  if (wrist_fresh_) {
    // Placed with the camera pose of the frame's stamp (up to PoseHistory's 256 ms back).
    Eigen::Isometry3d T_w_e = Eigen::Isometry3d::Identity();
    if (camera_poses_.at(wrist_.stamp_ns, T_w_e)) {
      estimator_.update(wrist_.measurement, T_w_e, wrist_.stamp_ns);
    }
  }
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
  if (cmd.recentre && recentre_requested_ns_ < 0) {
    recentre_requested_ns_ = record_.t_ns;
  }
  if (recentre_requested_ns_ >= 0) {
    recentre();
  }
  const control::ObjectEstimate& object = estimator_.estimate();
  if (options_.pivot_from_estimator) {
    // A lost object keeps its last pivot (DESIGN §5: freeze the estimate); the supervisor stops
    // orbiting about it.
    input_.pivot_w = object.p_o_w;
    input_.pivot_valid = object.has_pivot;
  } else {
    input_.pivot_w = options_.pivot_w;
    input_.pivot_valid = options_.pivot_known;
  }
  input_.object_footprint = options_.object_footprint;
  int n = 0;
  for (int i = 0; i < options_.known_obstacle_count && n < control::kMaxObstacles; ++i) {
    input_.obstacles[static_cast<std::size_t>(n++)] =
        options_.known_obstacles[static_cast<std::size_t>(i)];
  }
  scan_obstacle_count_ = scan_memory_.nearest(
      std::span<control::CircleObstacle>(input_.obstacles.data() + n,
                                         static_cast<std::size_t>(control::kMaxObstacles - n)),
      state_.base);
  input_.obstacle_count = n + scan_obstacle_count_;
  if (!configuration_ok_) {
    // Kinematics of a NaN or impossible q mean nothing: the supervisor faults this cycle.
    u_.setZero();
    return;
  }
  u_ = controller_.step(state_, input_).u;
  camera_poses_.push(record_.t_ns, controller_.kinematics().T_w_e);
}

void Cycle::recentre() noexcept {
  // The request waits for the estimator's next confident frame (the camera runs slower than the
  // loop), for at most kRecentreWindowNs: a pivot picked later than that is not what the operator
  // saw, so the request is then dropped.
  constexpr std::int64_t kRecentreWindowNs = 500'000'000;
  if (record_.t_ns - recentre_requested_ns_ > kRecentreWindowNs) {
    recentre_requested_ns_ = -1;
    estimator_.cancel_recentre();
    return;
  }
  if (record_.t_ns == recentre_requested_ns_) {
    estimator_.request_recentre();
    return;
  }
  if (!wrist_fresh_ || !estimator_.estimate().recentred) {
    return;
  }
  recentre_requested_ns_ = -1;
  options_.pivot_from_estimator = true;
  // No jump: orbit at the distance it sees now (the camera pose one period old, while the arm
  // moves at most a few mm in it).
  const double r =
      (estimator_.estimate().p_o_w - controller_.kinematics().T_w_e.translation()).norm();
  controller_.orbit().set_r_d(r);
  ++recentres_;
}

void Cycle::supervise() noexcept {
  const control::ControlOutput& out = controller_.step_output();
  SupervisorInputs in;
  in.now_ns = record_.t_ns;
  in.operator_engaged = record_.command.engaged;
  in.command_stamp_ns = record_.command.stamp_ns;
  in.mode = record_.command.mode;
  in.reset_requested = record_.command.reset_faults;
  in.arm_fresh = arm_fresh_;
  in.base_fresh = base_fresh_;
  // A drive whose reply says "fault" but names no flag is faulted all the same.
  in.drive_faults = drive_faults_ | (drive_reported_fault_ ? hal::kFaultEmergencyStop : 0u);
  in.last_usable_range_ns = std::min(last_usable_scan_ns_, last_usable_wrist_ns_);
  in.object_lost = options_.pivot_from_estimator && estimator_.estimate().lost;
  in.configuration_ok = configuration_ok_;
  in.controller_fallback = configuration_ok_ && (out.fallback || !u_.allFinite());
  in.qp_iteration_capped = configuration_ok_ && out.status == control::qp::Status::iteration_limit;
  in.overrun_streak = loop_.overrun_streak;
  in.stop_requested = loop_.stop_requested;
  in.at_rest = (u_prev_.array() == 0.0).all();
  decision_ = supervisor_.update(in);
  switch (decision_.action) {
    case SupervisorAction::follow:
      break;
    case SupervisorAction::brake:
      u_ = control::brake_step(params_, model_.base, u_prev_);
      controller_.set_applied_command(u_);
      break;
    case SupervisorAction::zero:
      u_.setZero();
      controller_.set_applied_command(u_);
      break;
  }
  if (decision_.reset_drives) {
    reset_drives();
  }
}

void Cycle::reset_drives() noexcept {
  dev_.arm.reset_faults();
  dev_.base.reset_faults();
  dev_.arm.enable(true);
  dev_.base.enable(true);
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
  record_.stop_reasons = decision_.stop_reasons;
  record_.supervisor_state = supervisor_.state();
  record_.fault_causes = supervisor_.fault_causes();
  record_.drive_faults = drive_faults_;
  record_.counters = supervisor_.counters();
  record_.loop = loop_;
  record_.pivot_w = input_.pivot_w;
  record_.camera_altitude = ks.T_w_e.translation().z();
  record_.view_error = control::view_error(ks, input_.pivot_w);
  record_.roll_error = ks.T_w_e.linear().col(1).z();
  record_.r = (input_.pivot_w - ks.T_w_e.translation()).norm();
  record_.obstacle_count = scan_obstacle_count_;
  record_.object_confident = estimator_.estimate().measurement.confident;
  record_.object_lost = estimator_.estimate().lost;
  record_.pivot_estimated = options_.pivot_from_estimator;
}

void Cycle::step(const LoopStatus& loop) noexcept {
  loop_ = loop;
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
  if (status_ != nullptr) {
    status_->publish(record_);
  }
  if (telemetry_ != nullptr) {
    telemetry_->try_push(record_);  // full: dropped and counted by the ring, never waited for
  }
  lap(Phase::record);
  ++cycle_;
}

}  // namespace orbit::fw
