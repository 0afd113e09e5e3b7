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
      drive_(sim.config().drive_command_timeout_ns) {}

void SimArm::stop() noexcept {
  sim_.set_arm_command(control::ArmVector::Zero());
}

hal::IoResult SimArm::enable(bool on) noexcept {
  drive_.enable(on, sim_.time_ns());
  if (!on) {
    stop();
  }
  return hal::IoResult::ok;
}

hal::IoResult SimArm::read(hal::ArmFeedback& out) noexcept {
  if (delayed_reads_ > 0 && delay_clock_ != nullptr) {
    --delayed_reads_;
    delay_clock_->sleep_until_ns(delay_clock_->now_ns() + delay_ns_);
  }
  if (drive_.poll(sim_.time_ns())) {
    stop();
  }
  if (drive_.read_dropped()) {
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
  return drive_.faulted() ? hal::IoResult::fault : hal::IoResult::ok;
}

hal::IoResult SimArm::write_velocity(const std::array<double, hal::kArmJointCount>& qd) noexcept {
  for (double v : qd) {
    if (!std::isfinite(v)) {
      return hal::IoResult::rejected;
    }
  }
  if (drive_.poll(sim_.time_ns())) {
    stop();
  }
  const hal::IoResult accepted = drive_.accept_setpoint(sim_.time_ns());
  if (accepted != hal::IoResult::ok) {
    return accepted;
  }
  sim_.set_arm_command(control::ArmVector(qd.data()));
  return hal::IoResult::ok;
}

hal::IoResult SimArm::reset_faults() noexcept {
  drive_.reset_faults(sim_.time_ns());
  return hal::IoResult::ok;
}

void SimArm::set_drive_faults(std::uint32_t flags) noexcept {
  drive_.add_faults(flags);
  if (drive_.faulted()) {
    stop();
  }
}

}  // namespace orbit::sim
