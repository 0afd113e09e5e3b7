// Box bounds on u = (qd1..qd5, vx, vy, wz) from joint position limits (velocity dampers), velocity
// limits and the acceleration window around the previous command. Handled as QP bounds, not rows.
#pragma once

#include <array>
#include <cstdint>

#include "orbit/control/controller_params.hpp"
#include "orbit/control/robot_model.hpp"

namespace orbit::control {

// Which limit set a side of the box (reported to the operator when that side is active).
enum class BoundReason : std::uint8_t { position_limit, velocity_limit, acceleration_limit };

struct CommandBounds {
  ControlVector lower = ControlVector::Zero();
  ControlVector upper = ControlVector::Zero();
  std::array<BoundReason, kDofs> lower_reason{};
  std::array<BoundReason, kDofs> upper_reason{};
};

// Always returns lower ≤ upper. Precedence when the limits contradict each other (defined, so
// the QP stays feasible): the velocity limit caps the damper's push back from beyond a limit, and
// when the acceleration window lies wholly outside the rest, u brakes or speeds up at the
// acceleration limit towards it (the window's nearest edge).
// Damper: a joint with distance d ≥ 0 to its limit (minus the margin) may approach it no faster
// than min(damper_gain d, √(2 a d)), so it can always stop before the limit at the acceleration
// limit a; beyond the margin (d < 0) it must move back at damper_gain |d|.
CommandBounds command_bounds(const ControllerParams& params, const ArmModel& arm,
                             const ArmVector& q, const ControlVector& u_prev) noexcept;

}  // namespace orbit::control
