// hal::Base on the simulator: twist setpoints become wheel commands (mecanum inverse map) in the
// simulator; feedback is the wheels' true state (angles optionally quantized) and odometry.
// Odometry is the true base pose (the odometry frame is the world frame) plus optional white
// Gaussian noise on x, y and theta; the measured twist is the mecanum forward map of the true
// wheel velocities.
//
// Fault injection hooks, with the same meaning as SimArm's:
//  - drop_feedback(n): next n reads stale (last good feedback, fresh = false, counted);
//  - set_drive_faults(flags): latched faults; the wheels stop, write_twist and read return fault.
//  - SimConfig::drive_command_timeout_ns > 0: the drive watchdog, as for SimArm (write_twist).
#pragma once

#include <cstdint>

#include "orbit/hal/base.hpp"
#include "orbit/sim/drive_state.hpp"
#include "orbit/sim/rng.hpp"
#include "orbit/sim/simulator.hpp"

namespace orbit::sim {

class SimBase final : public hal::Base {
 public:
  explicit SimBase(Simulator& sim) noexcept;

  hal::IoResult enable(bool on) noexcept override;
  hal::IoResult read(hal::BaseFeedback& out) noexcept override;
  hal::IoResult write_twist(double vx, double vy, double wz) noexcept override;
  hal::DeviceStatus status() const noexcept override { return drive_.status(); }
  hal::IoResult reset_faults() noexcept override;

  void drop_feedback(int cycles) noexcept { drive_.drop_feedback(cycles); }
  void set_drive_faults(std::uint32_t flags) noexcept;

 private:
  void stop() noexcept;

  Simulator& sim_;
  Rng rng_;
  SimDriveState drive_;
  hal::BaseFeedback last_{};
};

}  // namespace orbit::sim
