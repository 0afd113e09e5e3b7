// The supervisor: orbitd's state machine and the fault table of DESIGN §5, as a pure function of
// one cycle's evidence. It does no I/O; the cycle gathers the evidence, asks for a decision and
// carries it out, so every reaction is testable without a clock or devices.
//
//   BOOT ──started──▶ IDLE ──operator engaged──▶ TELEOP(orbit | pan) ──operator gone, sensors
//                      ▲                              │  ▲   stale, object lost (orbit only),
//                      │                              │  │   stop request─────────────────────┐
//                      └──────── at rest ◀── STOPPING ◀─┘  └──── operator back ───────────────┘
//   any state ──drive fault, feedback lost N cycles, K overruns in a row, bad q──▶ FAULT
//   FAULT ──reset request while the deadman is released and the causes are gone──▶ IDLE
//
// In IDLE and STOPPING the command brakes from the last one (control::brake_step) until it is
// zero, so the robot never sees a velocity step; FAULT commands zero at once (the drives have
// faulted or cannot be trusted) and stays latched until an explicit reset.
#pragma once

#include <cstdint>

#include "orbit/control/whole_body_controller.hpp"

namespace orbit::fw {

enum class SupervisorState : std::uint8_t { boot, idle, teleop_orbit, teleop_pan, stopping, fault };
const char* to_string(SupervisorState s) noexcept;

// Why the supervisor did not pass the controller's command through (0: it did).
enum StopReason : std::uint32_t {
  kStopNone = 0,
  kStopOperator = 1u << 0,    // deadman released or the last command older than the timeout
  kStopRange = 1u << 1,       // a range sensor without a usable reading for longer than its timeout
  kStopController = 1u << 2,  // the QP gave no usable command (the controller brakes itself)
  kStopRequested = 1u << 3,   // SIGINT/SIGTERM: stop, then exit
  kStopFault = 1u << 4,       // FAULT: see the latched FaultCause bits
  // Orbiting with the object lost (no confident wrist estimate for the estimator's lost timeout):
  // the pivot is a memory, so orbit stops; pan (robot-centric) stays allowed to find it again.
  kStopObjectLost = 1u << 5,
};

// What latched FAULT (several at once are possible).
enum FaultCause : std::uint32_t {
  kCauseNone = 0,
  kCauseDrive = 1u << 0,          // a drive reports an error flag (over-current, I²t, …)
  kCauseFeedbackLost = 1u << 1,   // no drive feedback for drive_missed_cycles cycles in a row
  kCauseOverruns = 1u << 2,       // overrun_fault_count loop overruns in a row
  kCauseConfiguration = 1u << 3,  // measured q or base pose unusable (NaN, far beyond a limit)
};

struct SupervisorLimits {
  std::int64_t operator_timeout_ns = 250'000'000;
  std::int64_t range_stale_timeout_ns = 300'000'000;
  int drive_missed_cycles = 5;  // N: this many cycles without feedback in a row → FAULT
  int overrun_fault_count = 5;  // K: this many overruns in a row → FAULT
};

// One cycle's evidence, gathered by the cycle before it decides.
struct SupervisorInputs {
  std::int64_t now_ns = 0;
  bool operator_engaged = false;
  std::int64_t command_stamp_ns = 0;  // when the operator's newest command was issued
  control::ControlMode mode = control::ControlMode::orbit;
  bool reset_requested = false;  // the operator asks to clear a latched FAULT
  bool arm_fresh = false;        // fresh drive feedback this cycle
  bool base_fresh = false;
  std::uint32_t drive_faults = 0;         // hal::DriveFault bits of all drives
  std::int64_t last_usable_range_ns = 0;  // oldest of the sensors' newest usable readings
  bool object_lost = false;               // the wrist estimator reports the object lost
  bool configuration_ok = true;           // measured q and base pose usable
  bool controller_fallback = false;       // the QP gave no usable command
  bool qp_iteration_capped = false;       // some solve this cycle stopped at its iteration cap
  int overrun_streak = 0;                 // loop overruns in a row, up to the previous cycle
  bool stop_requested = false;            // SIGINT/SIGTERM
  bool at_rest = false;                   // the last command sent was exactly zero
};

enum class SupervisorAction : std::uint8_t {
  follow,  // send the controller's command
  brake,   // brake from the last command (control::brake_step)
  zero,    // send zero at once (FAULT, BOOT)
};

struct SupervisorDecision {
  SupervisorAction action = SupervisorAction::zero;
  std::uint32_t stop_reasons = kStopNone;
  bool reset_drives = false;  // clear the drives' latched faults and enable them again
};

// Events counted since start (telemetry and the timing report).
struct SupervisorCounters {
  std::int64_t operator_stops = 0;     // TELEOP left because the operator was gone
  std::int64_t range_stops = 0;        // TELEOP left because a range sensor was stale
  std::int64_t object_lost_stops = 0;  // TELEOP(orbit) left because the object was lost
  std::int64_t qp_fallbacks = 0;       // cycles whose QP gave no usable command
  std::int64_t qp_iteration_caps = 0;
  std::int64_t arm_feedback_missed = 0;  // cycles without fresh arm feedback (last one reused)
  std::int64_t base_feedback_missed = 0;
  std::int64_t faults = 0;  // times FAULT was entered
  std::int64_t resets = 0;  // times a reset left FAULT
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorLimits& limits) noexcept : limits_(limits) {}

  // BOOT → IDLE once the drives are enabled and the first feedback is in.
  void started() noexcept;
  SupervisorDecision update(const SupervisorInputs& in) noexcept;

  SupervisorState state() const noexcept { return state_; }
  std::uint32_t fault_causes() const noexcept { return causes_; }  // latched while in FAULT
  const SupervisorCounters& counters() const noexcept { return counters_; }
  int arm_missed_streak() const noexcept { return arm_missed_; }
  int base_missed_streak() const noexcept { return base_missed_; }

 private:
  std::uint32_t fault_conditions(const SupervisorInputs& in) const noexcept;
  void enter_fault(std::uint32_t causes) noexcept;

  SupervisorLimits limits_;
  SupervisorState state_ = SupervisorState::boot;
  std::uint32_t causes_ = kCauseNone;
  int arm_missed_ = 0;
  int base_missed_ = 0;
  SupervisorCounters counters_;
};

}  // namespace orbit::fw
