#include "orbit/sim/sim_base.hpp"

#include <cmath>

#include "orbit/sim/quantize.hpp"

namespace orbit::sim {

namespace {
constexpr std::uint64_t kBaseStream = 1;
static_assert(hal::kWheelCount == control::kWheels);
}  // namespace

SimBase::SimBase(Simulator& sim) noexcept
    : sim_(sim),
      rng_(device_seed(sim.config().seed, kBaseStream)),
      watchdog_(sim.config().drive_command_timeout_ns) {}

void SimBase::poll_watchdog() noexcept {
  if (status_.enabled && watchdog_.expired(sim_.time_ns())) {
    set_drive_faults(hal::kFaultCommTimeout);
  }
}

hal::IoResult SimBase::enable(bool on) noexcept {
  status_.enabled = on;
  watchdog_.kick(sim_.time_ns());
  if (!on) {
    sim_.set_base_command(control::BaseTwist::Zero());
  }
  return hal::IoResult::ok;
}

hal::IoResult SimBase::read(hal::BaseFeedback& out) noexcept {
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
  for (int i = 0; i < control::kWheels; ++i) {
    const auto is = static_cast<std::size_t>(i);
    double a = sim_.wheel_angle()[i];
    if (cfg.quantize_encoders) {
      a = quantize(a, cfg.wheel_encoder_resolution);
    }
    out.wheel_angle[is] = a;
    out.wheel_velocity[is] = sim_.wheel_velocity()[i];
  }
  const control::BasePose& pose = sim_.base_pose();
  out.x = pose.x;
  out.y = pose.y;
  out.theta = pose.theta;
  if (cfg.odometry_position_noise_std > 0.0) {
    out.x += cfg.odometry_position_noise_std * rng_.gaussian();
    out.y += cfg.odometry_position_noise_std * rng_.gaussian();
  }
  if (cfg.odometry_heading_noise_std > 0.0) {
    out.theta += cfg.odometry_heading_noise_std * rng_.gaussian();
  }
  const control::BaseTwist twist = sim_.base_twist();
  out.vx = twist.x();
  out.vy = twist.y();
  out.wz = twist.z();
  out.fresh = true;
  last_ = out;
  status_.missed_replies = 0;
  return status_.faults != hal::kFaultNone ? hal::IoResult::fault : hal::IoResult::ok;
}

hal::IoResult SimBase::write_twist(double vx, double vy, double wz) noexcept {
  if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(wz)) {
    return hal::IoResult::rejected;
  }
  poll_watchdog();
  if (status_.faults != hal::kFaultNone) {
    sim_.set_base_command(control::BaseTwist::Zero());
    return hal::IoResult::fault;
  }
  if (!status_.enabled) {
    return hal::IoResult::not_enabled;
  }
  watchdog_.kick(sim_.time_ns());
  sim_.set_base_command(control::BaseTwist(vx, vy, wz));
  return hal::IoResult::ok;
}

hal::IoResult SimBase::reset_faults() noexcept {
  status_.faults = hal::kFaultNone;
  watchdog_.kick(sim_.time_ns());
  return hal::IoResult::ok;
}

void SimBase::set_drive_faults(std::uint32_t flags) noexcept {
  status_.faults |= flags;
  if (status_.faults != hal::kFaultNone) {
    sim_.set_base_command(control::BaseTwist::Zero());
  }
}

}  // namespace orbit::sim
