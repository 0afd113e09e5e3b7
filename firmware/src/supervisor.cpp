#include "orbit/fw/supervisor.hpp"

namespace orbit::fw {

const char* to_string(SupervisorState s) noexcept {
  switch (s) {
    case SupervisorState::boot:
      return "boot";
    case SupervisorState::idle:
      return "idle";
    case SupervisorState::teleop_orbit:
      return "teleop_orbit";
    case SupervisorState::teleop_pan:
      return "teleop_pan";
    case SupervisorState::stopping:
      return "stopping";
    case SupervisorState::fault:
      return "fault";
  }
  return "?";
}

void Supervisor::started() noexcept {
  if (state_ == SupervisorState::boot) {
    state_ = SupervisorState::idle;
  }
}

std::uint32_t Supervisor::fault_conditions(const SupervisorInputs& in) const noexcept {
  std::uint32_t c = kCauseNone;
  if (in.drive_faults != 0) {
    c |= kCauseDrive;
  }
  if (arm_missed_ >= limits_.drive_missed_cycles || base_missed_ >= limits_.drive_missed_cycles) {
    c |= kCauseFeedbackLost;
  }
  if (in.overrun_streak >= limits_.overrun_fault_count) {
    c |= kCauseOverruns;
  }
  if (!in.configuration_ok) {
    c |= kCauseConfiguration;
  }
  return c;
}

void Supervisor::enter_fault(std::uint32_t causes) noexcept {
  if (state_ != SupervisorState::fault) {
    ++counters_.faults;
  }
  state_ = SupervisorState::fault;
  causes_ |= causes;
}

SupervisorDecision Supervisor::update(const SupervisorInputs& in) noexcept {
  // A missing reply is bridged with the last feedback (the cycle keeps it) and counted; only a
  // run of drive_missed_cycles of them is a fault.
  arm_missed_ = in.arm_fresh ? 0 : arm_missed_ + 1;
  base_missed_ = in.base_fresh ? 0 : base_missed_ + 1;
  counters_.arm_feedback_missed += in.arm_fresh ? 0 : 1;
  counters_.base_feedback_missed += in.base_fresh ? 0 : 1;
  counters_.qp_fallbacks += in.controller_fallback ? 1 : 0;
  counters_.qp_iteration_caps += in.qp_iteration_capped ? 1 : 0;

  if (state_ == SupervisorState::boot) {
    return {SupervisorAction::zero, kStopNone, false};
  }
  const std::uint32_t conditions = fault_conditions(in);
  if (state_ == SupervisorState::fault) {
    causes_ |= conditions;  // what else went wrong meanwhile is reported too
    SupervisorDecision d{SupervisorAction::zero, kStopFault, false};
    // A reset is taken only with the deadman released, so the robot cannot start moving out of
    // FAULT on a command the operator gave before it. The drives' flags clear only once they have
    // been reset: every other cause is judged now, the drive flags again next cycle.
    if (in.reset_requested && !in.operator_engaged) {
      d.reset_drives = true;
      if ((conditions & ~kCauseDrive) == kCauseNone) {
        state_ = SupervisorState::idle;
        causes_ = kCauseNone;
        ++counters_.resets;
      }
    }
    return d;
  }
  if (conditions != kCauseNone) {
    enter_fault(conditions);
    return {SupervisorAction::zero, kStopFault, false};
  }

  std::uint32_t reasons = kStopNone;
  const bool operator_fresh =
      in.operator_engaged && in.now_ns - in.command_stamp_ns <= limits_.operator_timeout_ns;
  if (!operator_fresh) {
    reasons |= kStopOperator;
  }
  if (in.now_ns - in.last_usable_range_ns > limits_.range_stale_timeout_ns) {
    reasons |= kStopRange;
  }
  if (in.object_lost && in.mode == control::ControlMode::orbit) {
    reasons |= kStopObjectLost;
  }
  if (in.stop_requested) {
    reasons |= kStopRequested;
  }

  const bool teleop =
      state_ == SupervisorState::teleop_orbit || state_ == SupervisorState::teleop_pan;
  if (reasons == kStopNone) {
    state_ = in.mode == control::ControlMode::pan ? SupervisorState::teleop_pan
                                                  : SupervisorState::teleop_orbit;
  } else {
    if (teleop) {
      state_ = SupervisorState::stopping;
      counters_.operator_stops += (reasons & kStopOperator) != 0 ? 1 : 0;
      counters_.range_stops += (reasons & kStopRange) != 0 ? 1 : 0;
      counters_.object_lost_stops += (reasons & kStopObjectLost) != 0 ? 1 : 0;
    }
    if (state_ == SupervisorState::stopping && in.at_rest) {
      state_ = SupervisorState::idle;
    }
  }

  const bool following =
      state_ == SupervisorState::teleop_orbit || state_ == SupervisorState::teleop_pan;
  if (!following) {
    return {SupervisorAction::brake, reasons, false};
  }
  if (in.controller_fallback) {
    return {SupervisorAction::brake, kStopController, false};
  }
  return {SupervisorAction::follow, kStopNone, false};
}

}  // namespace orbit::fw
