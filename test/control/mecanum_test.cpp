// Mecanum base kinematics: youbot_driver's FourSwedishWheelOmniBaseKinematic, facts sheet
// section 2.
#include <gtest/gtest.h>

#include <random>

#include "orbit/control/mecanum.hpp"

namespace orbit::control {
namespace {

// youbot_driver defaults (facts sheet section 2): r = 0.0475, lx = 0.47 / 2, ly = 0.30 / 2.
constexpr MecanumModel kYoubot{0.0475, 0.235, 0.15};

TEST(Mecanum, ForwardThenInverseIsIdentityOnTwists) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    const BaseTwist t(v(rng), v(rng), 2.0 * v(rng));
    const BaseTwist back = mecanum_base_twist(kYoubot, mecanum_wheel_speeds(kYoubot, t));
    ASSERT_LE((back - t).cwiseAbs().maxCoeff(), 1e-14) << n;
  }
}

TEST(Mecanum, InverseThenForwardIsIdentityOnTheRangeAndProjectsTheRest) {
  std::mt19937_64 rng(100);
  std::uniform_real_distribution<double> v(-20.0, 20.0);
  // (1, -1, -1, 1): the wheels fight each other, the base does not move.
  const WheelVector fight(1.0, -1.0, -1.0, 1.0);
  EXPECT_LE(mecanum_base_twist(kYoubot, fight).cwiseAbs().maxCoeff(), 1e-15);
  for (int n = 0; n < 1000; ++n) {
    const WheelVector any(v(rng), v(rng), v(rng), v(rng));
    // Consistent wheel speeds (in the 3-D range) come back unchanged...
    const WheelVector consistent = mecanum_wheel_speeds(kYoubot, mecanum_base_twist(kYoubot, any));
    const WheelVector again =
        mecanum_wheel_speeds(kYoubot, mecanum_base_twist(kYoubot, consistent));
    ASSERT_LE((again - consistent).cwiseAbs().maxCoeff(), 1e-12) << n;
    // ...and an arbitrary vector loses exactly its "fight" component.
    const WheelVector expected = any - fight * (fight.dot(any) / 4.0);
    ASSERT_LE((consistent - expected).cwiseAbs().maxCoeff(), 1e-12) << n;
  }
}

TEST(Mecanum, OneWheelMovesTheBaseAsYoubotDriverSays) {
  // Only LF turning at 1 rad/s: vx = r/4 (-1), vy = r/4 (+1), wz = r / (4 (lx + ly)).
  const BaseTwist lf = mecanum_base_twist(kYoubot, WheelVector(1.0, 0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(lf[0], -0.011875);
  EXPECT_DOUBLE_EQ(lf[1], 0.011875);
  EXPECT_NEAR(lf[2], 0.0475 / 1.54, 1e-15);  // 0.0308441558...
  // RF: (+, +), LB: (-, -), RB: (+, -); all four turn the base counter-clockwise.
  const BaseTwist rf = mecanum_base_twist(kYoubot, WheelVector(0.0, 1.0, 0.0, 0.0));
  const BaseTwist lb = mecanum_base_twist(kYoubot, WheelVector(0.0, 0.0, 1.0, 0.0));
  const BaseTwist rb = mecanum_base_twist(kYoubot, WheelVector(0.0, 0.0, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(rf[0], 0.011875);
  EXPECT_DOUBLE_EQ(rf[1], 0.011875);
  EXPECT_DOUBLE_EQ(lb[0], -0.011875);
  EXPECT_DOUBLE_EQ(lb[1], -0.011875);
  EXPECT_DOUBLE_EQ(rb[0], 0.011875);
  EXPECT_DOUBLE_EQ(rb[1], -0.011875);
  EXPECT_DOUBLE_EQ(rf[2], lf[2]);
  EXPECT_DOUBLE_EQ(lb[2], lf[2]);
  EXPECT_DOUBLE_EQ(rb[2], lf[2]);
}

TEST(Mecanum, PureTwistsGiveTheYoubotDriverWheelPatterns) {
  // vx = 0.1 m/s: w = 0.1 / 0.0475 (-1, 1, -1, 1).
  const double a = 0.1 / 0.0475;  // 2.1052631578947367
  const WheelVector wx = mecanum_wheel_speeds(kYoubot, BaseTwist(0.1, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(wx[0], -a);
  EXPECT_DOUBLE_EQ(wx[1], a);
  EXPECT_DOUBLE_EQ(wx[2], -a);
  EXPECT_DOUBLE_EQ(wx[3], a);
  // vy = 0.1 m/s: (1, 1, -1, -1) a.
  const WheelVector wy = mecanum_wheel_speeds(kYoubot, BaseTwist(0.0, 0.1, 0.0));
  EXPECT_DOUBLE_EQ(wy[0], a);
  EXPECT_DOUBLE_EQ(wy[1], a);
  EXPECT_DOUBLE_EQ(wy[2], -a);
  EXPECT_DOUBLE_EQ(wy[3], -a);
  // wz = 1 rad/s: all (lx + ly) / r = 0.385 / 0.0475 = 8.105263157894736.
  const WheelVector ww = mecanum_wheel_speeds(kYoubot, BaseTwist(0.0, 0.0, 1.0));
  for (int i = 0; i < kWheels; ++i) EXPECT_NEAR(ww[i], 0.385 / 0.0475, 1e-14) << i;
}

}  // namespace
}  // namespace orbit::control
