// youbot_driver FourSwedishWheelOmniBaseKinematic, formulas in mecanum.hpp.
#include "orbit/control/mecanum.hpp"

namespace orbit::control {

WheelVector mecanum_wheel_speeds(const MecanumModel& model, const BaseTwist& twist) noexcept {
  const double r = model.wheel_radius;
  const double from_x = twist[0] / r;
  const double from_y = twist[1] / r;
  const double from_w = (model.lx + model.ly) / r * twist[2];
  WheelVector w;
  w << -from_x + from_y + from_w,  // LF
      from_x + from_y + from_w,    // RF
      -from_x - from_y + from_w,   // LB
      from_x - from_y + from_w;    // RB
  return w;
}

BaseTwist mecanum_base_twist(const MecanumModel& model, const WheelVector& w) noexcept {
  const double r = model.wheel_radius;
  BaseTwist t;
  t << r / 4.0 * (-w[0] + w[1] - w[2] + w[3]),  //
      r / 4.0 * (w[0] + w[1] - w[2] - w[3]),    //
      r / (4.0 * (model.lx + model.ly)) * (w[0] + w[1] + w[2] + w[3]);
  return t;
}

}  // namespace orbit::control
