// hal::Arm on the simulator: velocity setpoints go to Simulator::set_arm_command, feedback is the
// true joint state plus the configured noise and encoder quantization.
//
// Fault injection hooks (for the supervisor's tests):
//  - drop_feedback(n): the next n read() calls return stale, repeating the last good feedback
//    with fresh = false, and count missed_replies (consecutive) / total_missed_replies.
//  - set_drive_faults(flags): status().faults |= flags (hal::DriveFault bits). While any flag is
//    set the drives stop (command 0, decelerating through the lag and acceleration limit as a
//    drive's stop ramp would), write_velocity returns fault, read returns fault (with fresh
//    feedback). Latched until reset_faults().
//  - SimConfig::drive_command_timeout_ns > 0: the drive watchdog (drive_state.hpp); an
//    enabled arm without an accepted write_velocity for that long latches kFaultCommTimeout as
//    if set_drive_faults had been called.
//  - delay_replies(ns, n, clock): the next n read() calls each take ns of `clock` before they
//    return (a slow bus): a lockstep clock advances simulated time, a real clock really sleeps.
//    This is how a test makes the loop overrun.
//  - freeze_joint(j, on): joint j jams (holds its position, velocity 0), silently: the drive
//    reports no fault, as with a mechanical block the controller must notice from feedback.
#pragma once

#include <cstdint>

#include "orbit/hal/arm.hpp"
#include "orbit/hal/clock.hpp"
#include "orbit/sim/drive_state.hpp"
#include "orbit/sim/rng.hpp"
#include "orbit/sim/simulator.hpp"

namespace orbit::sim {

class SimArm final : public hal::Arm {
 public:
  explicit SimArm(Simulator& sim) noexcept;

  hal::IoResult enable(bool on) noexcept override;
  hal::IoResult read(hal::ArmFeedback& out) noexcept override;
  hal::IoResult write_velocity(const std::array<double, hal::kArmJointCount>& qd) noexcept override;
  hal::DeviceStatus status() const noexcept override { return drive_.status(); }
  hal::IoResult reset_faults() noexcept override;

  void drop_feedback(int cycles) noexcept { drive_.drop_feedback(cycles); }
  void set_drive_faults(std::uint32_t flags) noexcept;
  void freeze_joint(int joint, bool on) noexcept { sim_.freeze_joint(joint, on); }
  void delay_replies(std::int64_t ns, int reads, hal::Clock& clock) noexcept {
    delay_ns_ = ns;
    delayed_reads_ = reads;
    delay_clock_ = &clock;
  }

 private:
  void stop() noexcept;

  Simulator& sim_;
  Rng rng_;
  SimDriveState drive_;
  hal::ArmFeedback last_{};
  std::int64_t delay_ns_ = 0;
  int delayed_reads_ = 0;
  hal::Clock* delay_clock_ = nullptr;
};

}  // namespace orbit::sim
