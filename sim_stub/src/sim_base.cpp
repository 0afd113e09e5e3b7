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
      drive_(sim.config().drive_command_timeout_ns) {}

void SimBase::stop() noexcept {
  sim_.set_base_command(control::BaseTwist::Zero());
}

hal::IoResult SimBase::enable(bool on) noexcept {
  drive_.enable(on, sim_.time_ns());
  if (!on) {
    stop();
  }
  return hal::IoResult::ok;
}

hal::IoResult SimBase::read(hal::BaseFeedback& out) noexcept {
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
  return drive_.faulted() ? hal::IoResult::fault : hal::IoResult::ok;
}

hal::IoResult SimBase::write_twist(double vx, double vy, double wz) noexcept {
  if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(wz)) {
    return hal::IoResult::rejected;
  }
  if (drive_.poll(sim_.time_ns())) {
    stop();
  }
  const hal::IoResult accepted = drive_.accept_setpoint(sim_.time_ns());
  if (accepted != hal::IoResult::ok) {
    return accepted;
  }
  sim_.set_base_command(control::BaseTwist(vx, vy, wz));
  return hal::IoResult::ok;
}

hal::IoResult SimBase::reset_faults() noexcept {
  drive_.reset_faults(sim_.time_ns());
  return hal::IoResult::ok;
}

void SimBase::set_drive_faults(std::uint32_t flags) noexcept {
  drive_.add_faults(flags);
  if (drive_.faulted()) {
    stop();
  }
}

}  // namespace orbit::sim
