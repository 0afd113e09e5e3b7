#include "orbit/sim/sim_arm.hpp"

#include <cmath>

#include "orbit/sim/quantize.hpp"

namespace orbit::sim {

namespace {
constexpr std::uint64_t kArmStream = 0;
static_assert(hal::kArmJointCount == control::kArmJoints);
}  // namespace

SimArm::SimArm(Simulator& sim) noexcept
    : sim_(sim),
      rng_(device_seed(sim.config().seed, kArmStream)),
      watchdog_(sim.config().drive_command_timeout_ns) {}

void SimArm::poll_watchdog() noexcept {
  if (status_.enabled && watchdog_.expired(sim_.time_ns())) {
    set_drive_faults(hal::kFaultCommTimeout);
  }
}

hal::IoResult SimArm::enable(bool on) noexcept {
  status_.enabled = on;
  watchdog_.kick(sim_.time_ns());
  if (!on) {
    sim_.set_arm_command(control::ArmVector::Zero());
  }
  return hal::IoResult::ok;
}

hal::IoResult SimArm::read(hal::ArmFeedback& out) noexcept {
  poll_watchdog();
  if (dropout_ > 0) {
    --dropout_;
    ++status_.missed_replies;
    ++status_.total_missed_replies;
    out = last_;
    out.fresh = false;
    return hal::IoResult::stale;
  }
  const SimConfig& cfg = sim_.config();
  out.stamp_ns = sim_.time_ns();
  for (int j = 0; j < control::kArmJoints; ++j) {
    const auto js = static_cast<std::size_t>(j);
    double p = sim_.q()[j];
    if (cfg.arm_position_noise_std > 0.0) {
      p += cfg.arm_position_noise_std * rng_.gaussian();
    }
    if (cfg.quantize_encoders) {
      p = quantize(p, cfg.arm_encoder_resolution[js]);
    }
    out.position[js] = p;
    out.velocity[js] = sim_.qd()[j];
    out.effort[js] = 0.0;  // the kinematic simulator has no dynamics
  }
  out.fresh = true;
  last_ = out;
  status_.missed_replies = 0;
  return status_.faults != hal::kFaultNone ? hal::IoResult::fault : hal::IoResult::ok;
}

hal::IoResult SimArm::write_velocity(const std::array<double, hal::kArmJointCount>& qd) noexcept {
  for (double v : qd) {
    if (!std::isfinite(v)) {
      return hal::IoResult::rejected;
    }
  }
  poll_watchdog();
  if (status_.faults != hal::kFaultNone) {
    sim_.set_arm_command(control::ArmVector::Zero());
    return hal::IoResult::fault;
  }
  if (!status_.enabled) {
    return hal::IoResult::not_enabled;
  }
  watchdog_.kick(sim_.time_ns());
  sim_.set_arm_command(control::ArmVector(qd.data()));
  return hal::IoResult::ok;
}

hal::IoResult SimArm::reset_faults() noexcept {
  status_.faults = hal::kFaultNone;
  watchdog_.kick(sim_.time_ns());
  return hal::IoResult::ok;
}

void SimArm::set_drive_faults(std::uint32_t flags) noexcept {
  status_.faults |= flags;
  if (status_.faults != hal::kFaultNone) {
    sim_.set_arm_command(control::ArmVector::Zero());
  }
}

}  // namespace orbit::sim
