// Simulator dynamics and time: the lag against its analytic solution, the limits, the base's
// closed-form arc, the lockstep clock and determinism.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "orbit/control/mecanum.hpp"
#include "orbit/sim/lockstep_clock.hpp"
#include "orbit/sim/simulator.hpp"
#include "sim_test_model.hpp"

namespace orbit::sim {
namespace {

using test::ideal_config;
using test::youbot_model;

constexpr std::int64_t kMs = 1'000'000;

// Relative error with an absolute floor at 1e-300 (for exact zeros).
double rel_err(double x, double ref) {
  return std::abs(x - ref) / std::max(std::abs(ref), 1e-300);
}

// Commands of 0.5 rad/s away from each joint's q = 0 limit (joint 3's range is [-5.18, 0]).
control::ArmVector away_from_zero(double speed) {
  control::ArmVector cmd;
  for (int j = 0; j < control::kArmJoints; ++j) {
    cmd[j] = youbot_model().arm.joints[static_cast<std::size_t>(j)].upper > 0.0 ? speed : -speed;
  }
  return cmd;
}

// Starting at q = 0 keeps the displacement equal to q, so relative errors are not swamped by
// rounding of a large offset.
TEST(SimArmDynamics, LagStepResponseMatchesAnalyticExponential) {
  SimConfig cfg;
  cfg.arm_lag_tau = 0.020;
  cfg.arm_max_acceleration.fill(kSimInf);  // isolate the lag
  Simulator sim(youbot_model(), cfg);
  const control::ArmVector cmd = away_from_zero(0.5);
  sim.set_arm_command(cmd);
  const double tau = cfg.arm_lag_tau;
  double worst_v = 0.0;
  double worst_p = 0.0;
  for (int k = 1; k <= 300; ++k) {  // 15 tau
    sim.step(kMs);
    const double t = k * 1e-3;
    for (int j = 0; j < control::kArmJoints; ++j) {
      const double v_ref = -cmd[j] * std::expm1(-t / tau);             // cmd (1 - e^{-t/tau})
      const double p_ref = cmd[j] * (t + tau * std::expm1(-t / tau));  // its integral
      worst_v = std::max(worst_v, rel_err(sim.qd()[j], v_ref));
      worst_p = std::max(worst_p, rel_err(sim.q()[j], p_ref));
    }
  }
  std::printf("[ measured ] lag: worst relative error v %.3g, q %.3g\n", worst_v, worst_p);
  EXPECT_LE(worst_v, 1e-12);
  EXPECT_LE(worst_p, 1e-12);
  // And it did respond: at 15 tau the velocity is within e^-15 of the command.
  EXPECT_NEAR(sim.qd()[0], 0.5, 0.5 * 1e-6);
}

// Variable step lengths must give the same exact solution (the discretisation is exact for any dt).
TEST(SimArmDynamics, LagIsExactForUnevenSteps) {
  SimConfig cfg;
  cfg.arm_max_acceleration.fill(kSimInf);
  Simulator sim(youbot_model(), cfg);
  const control::ArmVector cmd = away_from_zero(0.3);
  sim.set_arm_command(cmd);
  const std::int64_t steps[] = {1 * kMs, 7 * kMs, 250'000, 13 * kMs, 4 * kMs, 40 * kMs};
  std::int64_t t_ns = 0;
  for (std::int64_t dt : steps) {
    sim.step(dt);
    t_ns += dt;
    const double t = static_cast<double>(t_ns) * 1e-9;
    const double v_ref = -cmd[1] * std::expm1(-t / cfg.arm_lag_tau);
    const double p_ref = cmd[1] * (t + cfg.arm_lag_tau * std::expm1(-t / cfg.arm_lag_tau));
    EXPECT_LE(rel_err(sim.qd()[1], v_ref), 1e-12) << "t = " << t;
    EXPECT_LE(rel_err(sim.q()[1], p_ref), 1e-12) << "t = " << t;
  }
  EXPECT_EQ(sim.time_ns(), t_ns);
}

// tau = 0 is chosen over "after the lag has settled": a lag only converges asymptotically, so a
// settled state is never exactly the command and an exactness test would need a tolerance that
// hides integration errors. With tau = 0 the only error left is rounding.
TEST(SimArmDynamics, ConstantVelocityIntegrationIsExactWithoutLag) {
  SimConfig cfg = ideal_config();
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  control::ArmVector cmd;
  cmd << 0.3, -0.2, 0.25, -0.4, 1.0;
  sim.set_arm_command(cmd);
  for (int k = 1; k <= 500; ++k) {
    sim.step(kMs);
    for (int j = 0; j < control::kArmJoints; ++j) {
      EXPECT_EQ(sim.qd()[j], cmd[j]);
      ASSERT_NEAR(sim.q()[j], cfg.initial_q[j] + cmd[j] * k * 1e-3, 1e-12) << "joint " << j;
    }
  }
}

TEST(SimArmDynamics, SettledLagMovesAtTheCommandedVelocity) {
  SimConfig cfg;
  cfg.arm_max_acceleration.fill(kSimInf);
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  control::ArmVector cmd;
  cmd << 0.1, -0.1, 0.1, 0.1, 0.1;  // joint 2 starts 4e-5 below its upper limit
  sim.set_arm_command(cmd);
  for (int k = 0; k < 1000; ++k) {
    sim.step(kMs);  // 50 tau: residual e^-50 below one ulp
  }
  const control::ArmVector q1 = sim.q();
  for (int k = 0; k < 200; ++k) {
    sim.step(kMs);
  }
  // 200 additions of 1e-4 to q ~ 3 rad, each rounded by <= ulp(3)/2 = 2.2e-16: <= 4.4e-14.
  for (int j = 0; j < control::kArmJoints; ++j) {
    EXPECT_NEAR(sim.q()[j] - q1[j], cmd[j] * 0.2, 1e-13);
  }
}

TEST(SimArmDynamics, VelocityLimitSaturates) {
  SimConfig cfg;
  cfg.arm_max_acceleration.fill(kSimInf);
  Simulator sim(youbot_model(), cfg);
  sim.set_arm_command(away_from_zero(10.0));  // far above pi/2
  const double v_max = youbot_model().arm.joints[0].max_velocity;
  bool reached = false;
  for (int k = 0; k < 200; ++k) {
    const double q0 = sim.q()[0];
    const double v0 = sim.qd()[0];
    sim.step(kMs);
    ASSERT_LE(std::abs(sim.qd()[0]), v_max);
    if (v0 == v_max) {  // held at the limit: the position grows at exactly v_max
      EXPECT_NEAR(sim.q()[0] - q0, v_max * 1e-3, 1e-15);
      reached = true;
    }
  }
  EXPECT_TRUE(reached);
  EXPECT_EQ(sim.qd()[0], v_max);
  EXPECT_EQ(sim.qd()[2], -youbot_model().arm.joints[2].max_velocity);
}

TEST(SimArmDynamics, AccelerationLimitSaturates) {
  SimConfig cfg;  // default lag and the facts sheet's AP11 accelerations
  Simulator sim(youbot_model(), cfg);
  sim.set_arm_command(away_from_zero(1.0));
  const double a = cfg.arm_max_acceleration[0];
  // Lag alone would accelerate at (cmd - v)/tau = 50 rad/s^2 initially: the limit acts while
  // (cmd - v)(1 - e^{-dt/tau}) > a dt, i.e. v < ~0.97; 500 ms (v = 0.67) is well inside.
  for (int k = 1; k <= 500; ++k) {
    const double v0 = sim.qd()[0];
    sim.step(kMs);
    const double t = k * 1e-3;
    ASSERT_NEAR(sim.qd()[0] - v0, a * 1e-3, 1e-15) << "step " << k;
    ASSERT_LE(rel_err(sim.q()[0], 0.5 * a * t * t), 1e-12) << "step " << k;
  }
  // Later the lag takes over; the step never exceeds the limit.
  for (int k = 0; k < 2000; ++k) {
    const control::ArmVector v0 = sim.qd();
    sim.step(kMs);
    for (int j = 0; j < control::kArmJoints; ++j) {
      ASSERT_LE(std::abs(sim.qd()[j] - v0[j]), cfg.arm_max_acceleration[j] * 1e-3 * (1 + 1e-12));
    }
  }
  EXPECT_NEAR(sim.qd()[0], 1.0, 1e-9);
}

TEST(SimArmDynamics, PositionLimitStopsTheJoint) {
  SimConfig cfg = ideal_config();
  control::ArmVector q0 = test::forward_pose();
  const double upper = youbot_model().arm.joints[0].upper;
  q0[0] = upper - 0.01;
  cfg.initial_q = q0;
  Simulator sim(youbot_model(), cfg);
  control::ArmVector cmd = control::ArmVector::Zero();
  cmd[0] = 1.0;
  sim.set_arm_command(cmd);
  for (int k = 0; k < 9; ++k) {
    sim.step(kMs);
  }
  EXPECT_LT(sim.q()[0], upper);
  sim.step(kMs);  // 10 ms at 1 rad/s reaches the stop (to rounding) ...
  sim.step(kMs);  // ... and the next step certainly crosses it
  EXPECT_EQ(sim.q()[0], upper);
  EXPECT_EQ(sim.qd()[0], 0.0);
  for (int k = 0; k < 10; ++k) {
    sim.step(kMs);  // pushing on: stays at the stop
  }
  EXPECT_EQ(sim.q()[0], upper);
  cmd[0] = -1.0;  // moving away is possible at once
  sim.set_arm_command(cmd);
  sim.step(kMs);
  EXPECT_NEAR(sim.q()[0], upper - 1e-3, 1e-15);
  // Lower stop of joint 3 likewise.
  sim.set_arm_position(control::ArmVector(0.1, 0.1, -5.18, 0.1, 0.1));
  cmd << 0, 0, -1.0, 0, 0;
  sim.set_arm_command(cmd);
  for (int k = 0; k < 10; ++k) {
    sim.step(kMs);
  }
  EXPECT_EQ(sim.q()[2], youbot_model().arm.joints[2].lower);
  EXPECT_EQ(sim.qd()[2], 0.0);
}

TEST(SimArmDynamics, FrozenJointHoldsWhateverItIsCommanded) {
  SimConfig cfg = ideal_config();
  cfg.initial_q = test::forward_pose();
  Simulator sim(youbot_model(), cfg);
  sim.set_arm_command(control::ArmVector::Constant(0.2));
  sim.freeze_joint(3, true);
  for (int k = 0; k < 100; ++k) {
    sim.step(kMs);
  }
  EXPECT_EQ(sim.q()[3], cfg.initial_q[3]);
  EXPECT_EQ(sim.qd()[3], 0.0);
  EXPECT_NEAR(sim.q()[2], cfg.initial_q[2] + 0.02, 1e-12);
  sim.freeze_joint(3, false);
  sim.step(kMs);
  EXPECT_NEAR(sim.q()[3], cfg.initial_q[3] + 2e-4, 1e-15);
}

TEST(SimArmDynamics, NonFiniteCommandsAreZeroedAndNonPositiveStepsIgnored) {
  Simulator sim(youbot_model(), ideal_config());
  control::ArmVector cmd = control::ArmVector::Constant(0.1);
  cmd[1] = std::nan("");
  sim.set_arm_command(cmd);
  EXPECT_EQ(sim.arm_command()[1], 0.0);
  sim.step(0);
  sim.step(-5);
  EXPECT_EQ(sim.time_ns(), 0);
  EXPECT_EQ(sim.q()[0], 0.0);
}

TEST(SimConfigValidation, RejectsBadParameters) {
  SimConfig cfg;
  cfg.arm_lag_tau = -1.0;
  EXPECT_THROW(Simulator(youbot_model(), cfg), std::invalid_argument);
  cfg = SimConfig{};
  cfg.arm_max_acceleration[2] = 0.0;
  EXPECT_THROW(Simulator(youbot_model(), cfg), std::invalid_argument);
  cfg = SimConfig{};
  cfg.wheel_max_velocity = std::nan("");
  EXPECT_THROW(Simulator(youbot_model(), cfg), std::invalid_argument);
  control::RobotModel m = youbot_model();
  m.base.wheel_radius = 0.0;
  EXPECT_THROW(Simulator(m, SimConfig{}), std::invalid_argument);
  EXPECT_NO_THROW(Simulator(youbot_model(), SimConfig{}));
}

// ---------------------------------------------------------------------------------------------
// Base

// Closed-form pose after time t under a constant body twist, written as a rotation about the
// instantaneous centre (an independent formula from the simulator's sin(phi)/phi one).
control::BasePose analytic_pose(const control::BasePose& p0, const control::BaseTwist& v,
                                double t) {
  const double w = v.z();
  if (w == 0.0) {
    return {p0.x + t * (std::cos(p0.theta) * v.x() - std::sin(p0.theta) * v.y()),
            p0.y + t * (std::sin(p0.theta) * v.x() + std::cos(p0.theta) * v.y()), p0.theta};
  }
  // Centre of rotation at body offset (-vy/w, vx/w).
  const auto rot = [](double th, double x, double y) {
    return Eigen::Vector2d(std::cos(th) * x - std::sin(th) * y,
                           std::sin(th) * x + std::cos(th) * y);
  };
  const Eigen::Vector2d c = Eigen::Vector2d(p0.x, p0.y) + rot(p0.theta, -v.y() / w, v.x() / w);
  const double th = p0.theta + w * t;
  const Eigen::Vector2d p = c + rot(th, v.y() / w, -v.x() / w);
  return {p.x(), p.y(), th};
}

void run_twist_and_compare(const control::BaseTwist& twist) {
  SimConfig cfg = ideal_config();
  cfg.initial_pose = {1.0, -2.0, 0.3};
  Simulator sim(youbot_model(), cfg);
  sim.set_base_command(twist);
  // The twist must be feasible, or the wheel velocity limit (still on) would change it.
  ASSERT_LT(sim.wheel_command().cwiseAbs().maxCoeff(), cfg.wheel_max_velocity);
  double worst = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    sim.step(kMs);
    const control::BasePose ref = analytic_pose(cfg.initial_pose, twist, k * 1e-3);
    worst =
        std::max({worst, std::abs(sim.base_pose().x - ref.x), std::abs(sim.base_pose().y - ref.y),
                  std::abs(sim.base_pose().theta - ref.theta)});
  }
  // Rounding only: 3000 additions, each off by at most half an ulp of |pose| <= 8, i.e.
  // <= 3000 * 8 * 2^-53 = 2.7e-12.
  EXPECT_LE(worst, 1e-11) << "twist " << twist.transpose();
  std::printf("[ measured ] arc (%g, %g, %g): worst pose error %.3g over 3 s\n", twist.x(),
              twist.y(), twist.z(), worst);
  // The robot really went somewhere.
  EXPECT_GT(std::hypot(sim.base_pose().x - 1.0, sim.base_pose().y + 2.0) +
                std::abs(sim.base_pose().theta - 0.3),
            0.1);
}

TEST(SimBaseDynamics, ConstantTwistLandsOnTheAnalyticArc) {
  run_twist_and_compare({0.3, -0.2, 0.5});
  run_twist_and_compare({-0.1, 0.15, -0.8});
  run_twist_and_compare({0.0, 0.0, 1.5});  // turning on the spot
}

TEST(SimBaseDynamics, ConstantTwistWithoutRotationLandsOnTheLine) {
  run_twist_and_compare({0.4, 0.1, 0.0});
}

TEST(SimBaseDynamics, OneLongStepIsExactToo) {
  // The closed form does not depend on small steps: one 2 s step lands on the arc.
  const control::BasePose p0{0.5, 0.5, -2.0};
  for (const control::BaseTwist& v :
       {control::BaseTwist(0.3, -0.2, 0.5), control::BaseTwist(0.3, 0.2, 0.0)}) {
    const control::BasePose p = integrate_planar_twist(p0, v, 2.0);
    const control::BasePose ref = analytic_pose(p0, v, 2.0);
    EXPECT_NEAR(p.x, ref.x, 1e-14);
    EXPECT_NEAR(p.y, ref.y, 1e-14);
    EXPECT_NEAR(p.theta, ref.theta, 1e-15);
  }
}

TEST(SimBaseDynamics, SeriesBranchJoinsTheClosedFormContinuously) {
  // Either side of the |wz dt| = 1e-4 switch the results differ only by the change in wz.
  const control::BasePose p0{0.0, 0.0, 0.7};
  const double below = 0.999999e-4;
  const double above = 1.000001e-4;
  const control::BasePose a = integrate_planar_twist(p0, {1.0, 0.5, below}, 1.0);
  const control::BasePose b = integrate_planar_twist(p0, {1.0, 0.5, above}, 1.0);
  // d(pose)/d(wz) is O(1) m per rad/s here, so the 2e-10 change in wz moves it <= ~1e-10.
  EXPECT_NEAR(a.x, b.x, 2e-10);
  EXPECT_NEAR(a.y, b.y, 2e-10);
  // And the series itself matches the arc for a tiny rotation over a short step.
  const control::BasePose s = integrate_planar_twist(p0, {1.0, 0.5, 0.05}, 1e-3);
  const control::BasePose r = analytic_pose(p0, {1.0, 0.5, 0.05}, 1e-3);
  EXPECT_NEAR(s.x, r.x, 1e-14);
  EXPECT_NEAR(s.y, r.y, 1e-14);
}

TEST(SimBaseDynamics, WheelsFollowTheMecanumInverseMap) {
  Simulator sim(youbot_model(), ideal_config());
  const control::BaseTwist v(0.2, -0.1, 0.3);
  sim.set_base_command(v);
  sim.step(kMs);
  // youbot_driver's formulas written out (facts sheet section 2), k = (lx + ly) / r.
  const double r = 0.0475;
  const double k = (0.235 + 0.15) / r;
  const double expected[4] = {(-v.x() + v.y()) / r + k * v.z(), (v.x() + v.y()) / r + k * v.z(),
                              (-v.x() - v.y()) / r + k * v.z(), (v.x() - v.y()) / r + k * v.z()};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(sim.wheel_velocity()[i], expected[i], 1e-12);
    EXPECT_NEAR(sim.wheel_angle()[i], expected[i] * 1e-3, 1e-15);
  }
  const control::BaseTwist measured = sim.base_twist();
  EXPECT_NEAR((measured - v).norm(), 0.0, 1e-14);
}

TEST(SimBaseDynamics, WheelLimitsShapeTheBaseMotion) {
  SimConfig cfg;  // default lag, AP4 / AP11 at the wheels
  Simulator sim(youbot_model(), cfg);
  sim.set_base_command({2.0, 0.0, 0.0});  // 42 rad/s at the wheels: far above AP4
  for (int k = 0; k < 5000; ++k) {
    const control::WheelVector w0 = sim.wheel_velocity();
    sim.step(kMs);
    for (int i = 0; i < control::kWheels; ++i) {
      ASSERT_LE(std::abs(sim.wheel_velocity()[i]), cfg.wheel_max_velocity);
      ASSERT_LE(std::abs(sim.wheel_velocity()[i] - w0[i]),
                cfg.wheel_max_acceleration * 1e-3 * (1 + 1e-12));
    }
  }
  EXPECT_NEAR(sim.base_twist().x(), cfg.wheel_max_velocity * 0.0475, 1e-12);
  EXPECT_NEAR(sim.base_pose().y, 0.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Time

TEST(SimLockstepClock, SleepAdvancesSimulatedTimeInSubsteps) {
  Simulator a(youbot_model(), SimConfig{});
  Simulator b(youbot_model(), SimConfig{});
  LockstepClock clock(a, 3 * kMs);
  a.set_arm_command(control::ArmVector::Constant(0.4));
  b.set_arm_command(control::ArmVector::Constant(0.4));
  EXPECT_EQ(clock.now_ns(), 0);
  clock.sleep_until_ns(10 * kMs);
  EXPECT_EQ(clock.now_ns(), 10 * kMs);
  // Same as stepping 3, 3, 3, 1 ms by hand, bit for bit.
  for (std::int64_t dt : {3 * kMs, 3 * kMs, 3 * kMs, 1 * kMs}) {
    b.step(dt);
  }
  for (int j = 0; j < control::kArmJoints; ++j) {
    EXPECT_EQ(a.q()[j], b.q()[j]);
    EXPECT_EQ(a.qd()[j], b.qd()[j]);
  }
  clock.sleep_until_ns(5 * kMs);  // the past: returns at once
  EXPECT_EQ(clock.now_ns(), 10 * kMs);
  EXPECT_THROW(LockstepClock(a, 0), std::invalid_argument);
}

TEST(SimLockstepClock, StartTimeIsConfigurable) {
  SimConfig cfg;
  cfg.start_time_ns = 5'000'000'000;
  Simulator sim(youbot_model(), cfg);
  LockstepClock clock(sim);
  EXPECT_EQ(clock.now_ns(), 5'000'000'000);
  clock.sleep_until_ns(clock.now_ns() + 4 * kMs);
  EXPECT_EQ(sim.time_ns(), 5'004'000'000);
}

}  // namespace
}  // namespace orbit::sim
