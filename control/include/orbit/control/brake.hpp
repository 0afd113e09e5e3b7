// The safe stop used whenever a command must not be followed (QP without an answer, operator
// gone, stale sensors, stop request): the last command scaled down along its own direction.
#pragma once

#include "orbit/control/controller_params.hpp"
#include "orbit/control/robot_model.hpp"
#include "orbit/control/types.hpp"

namespace orbit::control {

// One period of braking from u_prev: u = s · u_prev with the smallest s in [0, 1) for which no
// axis changes by more than its acceleration limit · period and no wheel's speed by more than
// wheel_acceleration_limit · period. Scaling (not clipping each axis) keeps the robot on the path
// it was following, and every axis reaches zero in the same cycle. A non-finite u_prev gives 0
// (there is nothing meaningful to brake from).
ControlVector brake_step(const ControllerParams& params, const MecanumModel& base,
                         const ControlVector& u_prev) noexcept;

}  // namespace orbit::control
