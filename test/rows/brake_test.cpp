// control::brake_step against an independent reference: the largest step towards zero along
// u_prev that every axis' and every wheel's acceleration limit allow, found by bisection on the
// scale s; and the run of steps reaching exactly zero in the number of cycles the slowest axis or
// wheel needs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "orbit/control/brake.hpp"
#include "orbit/control/mecanum.hpp"
#include "test_robot.hpp"

namespace orbit::control {
namespace {

ControllerParams brake_params() {
  ControllerParams p;
  p.period = 0.004;
  p.arm_acceleration_limit << 2.0, 1.5, 2.5, 3.0, 4.0;
  p.base_acceleration_limit = BaseTwist(1.0, 0.8, 2.0);
  p.wheel_acceleration_limit = 7.3;
  return p;
}

// Whether u = s · u_prev is one period's change within every limit.
bool within_limits(const ControllerParams& p, const MecanumModel& base, const ControlVector& u_prev,
                   double s) {
  const ControlVector du = (1.0 - s) * u_prev;
  for (int i = 0; i < kDofs; ++i) {
    const double a =
        i < kArmJoints ? p.arm_acceleration_limit(i) : p.base_acceleration_limit(i - kArmJoints);
    if (std::abs(du(i)) > a * p.period * (1.0 + 1e-12)) {
      return false;
    }
  }
  const WheelVector dw = mecanum_wheel_speeds(base, du.tail<kBaseDofs>());
  return dw.cwiseAbs().maxCoeff() <= p.wheel_acceleration_limit * p.period * (1.0 + 1e-12);
}

TEST(BrakeStep, IsTheLargestStepTheLimitsAllowAlongTheCommand) {
  const ControllerParams p = brake_params();
  const MecanumModel base = test::youbot_robot_model().base;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> speed(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    ControlVector u_prev;
    for (int i = 0; i < kDofs; ++i) {
      u_prev(i) = speed(rng) * (trial % 3 == 0 ? 0.01 : 1.0);  // some within one step of rest
    }
    const ControlVector u = brake_step(p, base, u_prev);
    // Reference: the smallest s in [0, 1] with the step within the limits, by bisection.
    double lo = 0.0;  // s = lo may violate
    double hi = 1.0;  // s = 1 (no change) never violates
    if (within_limits(p, base, u_prev, 0.0)) {
      hi = 0.0;
    } else {
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (within_limits(p, base, u_prev, mid) ? hi : lo) = mid;
      }
    }
    if (hi == 0.0) {
      EXPECT_TRUE((u.array() == 0.0).all()) << "trial " << trial << ": within one step of rest";
      continue;
    }
    // u is s · u_prev with s equal to the reference within rounding.
    int k = 0;
    u_prev.cwiseAbs().maxCoeff(&k);
    const double s = u(k) / u_prev(k);
    EXPECT_NEAR(s, hi, 1e-9) << "trial " << trial;
    EXPECT_LT((u - s * u_prev).cwiseAbs().maxCoeff(), 1e-12) << "along the command";
    EXPECT_TRUE(within_limits(p, base, u_prev, s)) << "trial " << trial;
  }
}

TEST(BrakeStep, ReachesExactlyZeroInTheCyclesTheSlowestLimitNeeds) {
  const ControllerParams p = brake_params();
  const MecanumModel base = test::youbot_robot_model().base;
  ControlVector u;
  u << 0.5, -0.3, 0.2, 0.0, 0.9, 0.25, -0.1, 0.4;
  // Cycles each limit needs on its own; the brake needs the largest, rounded up.
  double needed = 0.0;
  for (int i = 0; i < kDofs; ++i) {
    const double a =
        i < kArmJoints ? p.arm_acceleration_limit(i) : p.base_acceleration_limit(i - kArmJoints);
    needed = std::max(needed, std::abs(u(i)) / (a * p.period));
  }
  const WheelVector w = mecanum_wheel_speeds(base, u.tail<kBaseDofs>());
  needed = std::max(needed, w.cwiseAbs().maxCoeff() / (p.wheel_acceleration_limit * p.period));
  int cycles = 0;
  while (!(u.array() == 0.0).all() && cycles < 10'000) {
    u = brake_step(p, base, u);
    ++cycles;
  }
  EXPECT_EQ(cycles, static_cast<int>(std::ceil(needed - 1e-9)));
}

TEST(BrakeStep, NonFiniteCommandGivesZero) {
  const ControllerParams p = brake_params();
  const MecanumModel base = test::youbot_robot_model().base;
  ControlVector u = ControlVector::Constant(0.3);
  u(6) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE((brake_step(p, base, u).array() == 0.0).all());
  u(6) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE((brake_step(p, base, u).array() == 0.0).all());
}

}  // namespace
}  // namespace orbit::control
