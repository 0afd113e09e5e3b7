// Mecanum (four Swedish wheel) base kinematics: wheel speeds <-> base twist.
//
// Exactly youbot_driver's FourSwedishWheelOmniBaseKinematic (facts sheet section 2, SlideRatio 1):
// wheels in slave order LF, RF, LB, RB; wheel speeds in rad/s with the drives' sign (no wheel is
// inverted); twist (vx, vy, wz) in the base frame, x forward, y left, wz counter-clockwise.
// With k = (lx + ly) / r:
//   w_LF = (-vx + vy) / r + k wz      vx = r/4 (-w_LF + w_RF - w_LB + w_RB)
//   w_RF = ( vx + vy) / r + k wz      vy = r/4 ( w_LF + w_RF - w_LB - w_RB)
//   w_LB = (-vx - vy) / r + k wz      wz = r / (4 (lx + ly)) (w_LF + w_RF + w_LB + w_RB)
//   w_RB = ( vx - vy) / r + k wz
// The forward map is the left inverse of the inverse map; wheel vectors along (1, -1, -1, 1)
// (wheels fighting each other) produce no base motion and are dropped by the forward map.
// Both functions need a valid model (r > 0, lx + ly > 0; see configuration_check.hpp).
#pragma once

#include "orbit/control/robot_model.hpp"

namespace orbit::control {

// Wheel angular speeds (LF, RF, LB, RB) that realise the base twist ("inverse kinematics" in
// youbot_driver's naming).
WheelVector mecanum_wheel_speeds(const MecanumModel& model, const BaseTwist& twist) noexcept;

// Base twist from measured wheel angular speeds ("forward kinematics" in youbot_driver's naming);
// the least-squares twist when the wheels are not consistent.
BaseTwist mecanum_base_twist(const MecanumModel& model, const WheelVector& wheels) noexcept;

}  // namespace orbit::control
