// Profile::at / Profile::active against values computed by hand from the definitions in
// scenario.hpp: inside the window, before it, after it, exactly at its edges; and no heap use.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "orbit/fw/scenario.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace orbit::fw {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTol = 1e-12;

Profile constant(double v, double start, double end) {
  Profile p;
  p.kind = ProfileKind::constant;
  p.value = v;
  p.start = start;
  p.end = end;
  return p;
}

Profile steps3() {
  Profile p;
  p.kind = ProfileKind::steps;
  p.start = 0.5;
  p.end = 10.0;
  p.times[0] = 1.0;
  p.times[1] = 3.0;
  p.times[2] = 6.0;
  p.values[0] = 0.5;
  p.values[1] = 0.6;
  p.values[2] = 0.45;
  p.step_count = 3;
  return p;
}

Profile sine(double phase, double offset) {
  Profile p;
  p.kind = ProfileKind::sine;
  p.start = 2.0;
  p.end = 28.0;
  p.amplitude = 0.08;
  p.period = 20.0;
  p.phase = phase;
  p.offset = offset;
  return p;
}

Profile ramp() {
  Profile p;
  p.kind = ProfileKind::ramp;
  p.start = 1.0;
  p.end = 5.0;
  p.from = 0.02;
  p.to = 0.1;
  return p;
}

TEST(ProfileNone, IsNeverDriven) {
  const Profile p;
  for (const double t : {-1.0, 0.0, 1.0, 1e6}) {
    EXPECT_FALSE(p.active(t)) << t;
    EXPECT_EQ(p.at(t), 0.0) << t;
  }
}

TEST(ProfileConstant, DrivenOnHalfOpenWindow) {
  const Profile p = constant(0.03, 2.0, 12.0);
  EXPECT_FALSE(p.active(0.0));
  EXPECT_EQ(p.at(0.0), 0.0);
  EXPECT_FALSE(p.active(1.999));
  EXPECT_EQ(p.at(1.999), 0.0);
  EXPECT_TRUE(p.active(2.0));  // start is inside
  EXPECT_EQ(p.at(2.0), 0.03);
  EXPECT_EQ(p.at(7.0), 0.03);
  EXPECT_TRUE(p.active(11.999));
  EXPECT_EQ(p.at(11.999), 0.03);
  EXPECT_FALSE(p.active(12.0));  // end is outside
  EXPECT_EQ(p.at(12.0), 0.0);
  EXPECT_EQ(p.at(100.0), 0.0);
}

TEST(ProfileConstant, DefaultWindowIsWholeRun) {
  const Profile p = constant(-0.05, 0.0, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(p.active(0.0));
  EXPECT_EQ(p.at(0.0), -0.05);
  EXPECT_EQ(p.at(1e6), -0.05);
  EXPECT_FALSE(p.active(-1e-9));  // before the run
}

TEST(ProfileConstant, NaNTimeIsNotDriven) {
  const Profile p = constant(0.03, 0.0, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(p.active(kNaN));
  EXPECT_EQ(p.at(kNaN), 0.0);
}

TEST(ProfileSteps, EachValueFromItsTimeOn) {
  const Profile p = steps3();
  EXPECT_FALSE(p.active(0.0));  // before start
  EXPECT_FALSE(p.active(0.7));  // after start, before times[0]: not driven, so r_d is never 0
  EXPECT_EQ(p.at(0.7), 0.0);
  EXPECT_TRUE(p.active(1.0));
  EXPECT_EQ(p.at(1.0), 0.5);
  EXPECT_EQ(p.at(2.999), 0.5);
  EXPECT_EQ(p.at(3.0), 0.6);
  EXPECT_EQ(p.at(5.999), 0.6);
  EXPECT_EQ(p.at(6.0), 0.45);
  EXPECT_TRUE(p.active(9.999));
  EXPECT_EQ(p.at(9.999), 0.45);  // the last value holds until end
  EXPECT_FALSE(p.active(10.0));
  EXPECT_EQ(p.at(10.0), 0.0);
  EXPECT_FALSE(p.active(kNaN));
  EXPECT_EQ(p.at(kNaN), 0.0);
}

TEST(ProfileSteps, FullCapacity) {
  Profile p;
  p.kind = ProfileKind::steps;
  p.step_count = kMaxProfileSteps;
  for (int i = 0; i < kMaxProfileSteps; ++i) {
    p.times[static_cast<std::size_t>(i)] = 0.5 * i;
    p.values[static_cast<std::size_t>(i)] = 0.01 * (i + 1);
  }
  for (int i = 0; i < kMaxProfileSteps; ++i) {
    EXPECT_EQ(p.at(0.5 * i), 0.01 * (i + 1)) << i;
    EXPECT_EQ(p.at(0.5 * i + 0.25), 0.01 * (i + 1)) << i;
  }
  EXPECT_EQ(p.at(1e3), 0.32);
}

TEST(ProfileSteps, BadCountNeverReadsOutside) {
  Profile p = steps3();
  p.step_count = kMaxProfileSteps + 5;  // hand-built nonsense: clamped, not UB
  EXPECT_TRUE(std::isfinite(p.at(9.0)));
  p.step_count = 0;
  EXPECT_FALSE(p.active(5.0));
  EXPECT_EQ(p.at(5.0), 0.0);
}

TEST(ProfileSine, QuarterPeriodsFromStart) {
  const Profile p = sine(0.0, 0.0);
  EXPECT_FALSE(p.active(1.999));
  EXPECT_EQ(p.at(1.999), 0.0);
  EXPECT_NEAR(p.at(2.0), 0.0, kTol);     // sin(0)
  EXPECT_NEAR(p.at(7.0), 0.08, kTol);    // sin(π/2)
  EXPECT_NEAR(p.at(12.0), 0.0, kTol);    // sin(π)
  EXPECT_NEAR(p.at(17.0), -0.08, kTol);  // sin(3π/2)
  EXPECT_NEAR(p.at(22.0), 0.0, kTol);    // sin(2π)
  EXPECT_NEAR(p.at(27.0), 0.08, kTol);   // sin(5π/2)
  // 3.5 s after start: 0.08 · sin(2π · 3.5 / 20) = 0.08 · sin(0.35 π) = 0.08 · 0.8910065241883679
  EXPECT_NEAR(p.at(5.5), 0.08 * 0.8910065241883679, kTol);
  EXPECT_TRUE(p.active(27.999));
  EXPECT_FALSE(p.active(28.0));
  EXPECT_EQ(p.at(28.0), 0.0);
}

TEST(ProfileSine, PhaseAndOffset) {
  const Profile p = sine(std::numbers::pi / 2.0, 0.01);
  EXPECT_NEAR(p.at(2.0), 0.09, kTol);    // 0.01 + 0.08 · sin(π/2)
  EXPECT_NEAR(p.at(7.0), 0.01, kTol);    // 0.01 + 0.08 · sin(π)
  EXPECT_NEAR(p.at(12.0), -0.07, kTol);  // 0.01 + 0.08 · sin(3π/2)
  EXPECT_EQ(p.at(1.0), 0.0);             // not driven: no offset either
}

TEST(ProfileRamp, LinearFromStartToEnd) {
  const Profile p = ramp();
  EXPECT_FALSE(p.active(0.999));
  EXPECT_EQ(p.at(0.999), 0.0);
  EXPECT_DOUBLE_EQ(p.at(1.0), 0.02);
  EXPECT_NEAR(p.at(2.0), 0.04, kTol);  // 0.02 + 0.08 · 1/4
  EXPECT_NEAR(p.at(3.0), 0.06, kTol);
  EXPECT_NEAR(p.at(4.0), 0.08, kTol);
  EXPECT_NEAR(p.at(4.999), 0.02 + 0.08 * 3.999 / 4.0, kTol);
  EXPECT_FALSE(p.active(5.0));  // `to` is approached, never held
  EXPECT_EQ(p.at(5.0), 0.0);
}

TEST(ProfileRamp, Decreasing) {
  Profile p = ramp();
  p.from = 0.6;
  p.to = 0.4;
  EXPECT_NEAR(p.at(3.0), 0.5, kTol);
}

TEST(ProfileCycles, CeilOfDurationOverPeriod) {
  EXPECT_EQ(cycle_count(30.0, 0.004), 7500);  // 7500.000000000001 in doubles
  EXPECT_EQ(cycle_count(26.0, 0.004), 6500);
  EXPECT_EQ(cycle_count(0.01, 0.004), 3);  // 2.5 cycles: the last one partly run
  EXPECT_EQ(cycle_count(0.3, 0.1), 3);     // 2.9999999999999996 in doubles
  EXPECT_EQ(cycle_count(40000.0, 0.004), 10000000);
  EXPECT_EQ(cycle_count(40000.004, 0.004), 10000001);
  EXPECT_EQ(cycle_count(0.0, 0.004), 0);
  EXPECT_EQ(cycle_count(1.0, 0.0), 0);
  EXPECT_EQ(cycle_count(kNaN, 0.004), 0);
  EXPECT_EQ(cycle_count(1e300, 1e-300), std::numeric_limits<std::int64_t>::max());
}

TEST(ProfileRealTime, EvaluationAllocatesNothing) {
  const Profile ps[] = {Profile{}, constant(0.03, 2.0, 12.0), steps3(), sine(0.3, 0.01), ramp()};
  double sum = 0.0;
  int active = 0;
  const test::AllocationCounter counter;
  for (const Profile& p : ps) {
    for (int k = 0; k < 3000; ++k) {
      const double t = 0.004 * k;
      sum += p.at(t);
      active += p.active(t) ? 1 : 0;
    }
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(active, 0);
  static_assert(noexcept(std::declval<const Profile&>().at(0.0)));
  static_assert(noexcept(std::declval<const Profile&>().active(0.0)));
}

}  // namespace
}  // namespace orbit::fw
