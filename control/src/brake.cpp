#include "orbit/control/brake.hpp"

#include <algorithm>
#include <cmath>

#include "orbit/control/mecanum.hpp"

namespace orbit::control {

ControlVector brake_step(const ControllerParams& params, const MecanumModel& base,
                         const ControlVector& u_prev) noexcept {
  if (!u_prev.allFinite() || params.period <= 0.0) {
    return ControlVector::Zero();
  }
  // steps: how many periods the slowest-braking axis or wheel needs to reach zero.
  double steps = 0.0;
  for (int i = 0; i < kDofs; ++i) {
    const double a = i < kArmJoints ? params.arm_acceleration_limit(i)
                                    : params.base_acceleration_limit(i - kArmJoints);
    steps = std::max(steps, std::abs(u_prev(i)) / (a * params.period));
  }
  const WheelVector wheels = mecanum_wheel_speeds(base, u_prev.segment<kBaseDofs>(kArmJoints));
  steps = std::max(
      steps, wheels.cwiseAbs().maxCoeff() / (params.wheel_acceleration_limit * params.period));
  if (!(steps > 1.0)) {
    return ControlVector::Zero();  // within one step of rest (or limits not positive)
  }
  return (1.0 - 1.0 / steps) * u_prev;
}

}  // namespace orbit::control
