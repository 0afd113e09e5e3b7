#include "orbit/control/command_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace orbit::control {

namespace {

// Fastest allowed approach speed to a limit at distance d (≥ 0: before it; < 0: beyond it, then
// negative, i.e. moving away is required).
double approach_speed(double d, double gain, double acceleration) noexcept {
  if (d < 0.0) {
    return gain * d;
  }
  return std::min(gain * d, std::sqrt(2.0 * acceleration * d));
}

void tighten_lower(CommandBounds& b, int i, double value, BoundReason reason) noexcept {
  if (value > b.lower(i)) {
    b.lower(i) = value;
    b.lower_reason[i] = reason;
  }
}

void tighten_upper(CommandBounds& b, int i, double value, BoundReason reason) noexcept {
  if (value < b.upper(i)) {
    b.upper(i) = value;
    b.upper_reason[i] = reason;
  }
}

}  // namespace

CommandBounds command_bounds(const ControllerParams& p, const ArmModel& arm, const ArmVector& q,
                             const ControlVector& u_prev) noexcept {
  CommandBounds b;
  ControlVector v_max;
  ControlVector a_max;
  v_max << p.arm_velocity_limit, p.base_velocity_limit;
  a_max << p.arm_acceleration_limit, p.base_acceleration_limit;
  for (int i = 0; i < kDofs; ++i) {
    b.lower(i) = -v_max(i);
    b.upper(i) = v_max(i);
    b.lower_reason[i] = BoundReason::velocity_limit;
    b.upper_reason[i] = BoundReason::velocity_limit;
  }
  for (int i = 0; i < kArmJoints; ++i) {
    const ArmJointModel& j = arm.joints[static_cast<std::size_t>(i)];
    const double to_upper = (j.upper - p.joint_margin) - q(i);
    const double to_lower = q(i) - (j.lower + p.joint_margin);
    // Clamped to the velocity box so that pushing back from beyond a limit never exceeds it.
    const double hi = std::max(approach_speed(to_upper, p.damper_gain, a_max(i)), -v_max(i));
    const double lo = std::min(-approach_speed(to_lower, p.damper_gain, a_max(i)), v_max(i));
    tighten_upper(b, i, hi, BoundReason::position_limit);
    tighten_lower(b, i, lo, BoundReason::position_limit);
  }
  for (int i = 0; i < kDofs; ++i) {
    const double w_lo = u_prev(i) - a_max(i) * p.period;
    const double w_hi = u_prev(i) + a_max(i) * p.period;
    if (w_lo > b.upper(i)) {  // must slow down faster than allowed: brake at the limit
      b.lower(i) = b.upper(i) = w_lo;
      b.lower_reason[i] = b.upper_reason[i] = BoundReason::acceleration_limit;
    } else if (w_hi < b.lower(i)) {
      b.lower(i) = b.upper(i) = w_hi;
      b.lower_reason[i] = b.upper_reason[i] = BoundReason::acceleration_limit;
    } else {
      tighten_lower(b, i, w_lo, BoundReason::acceleration_limit);
      tighten_upper(b, i, w_hi, BoundReason::acceleration_limit);
    }
  }
  return b;
}

}  // namespace orbit::control
