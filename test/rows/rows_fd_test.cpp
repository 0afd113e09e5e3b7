// Every constraint row's gradient against central finite differences of its value f(q), along
// each of the 8 command directions (the base moved as q̇ = (u_arm, R(θ)(vx, vy), wz)).
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "orbit/control/safety_rows.hpp"
#include "orbit/control/task_rows.hpp"
#include "test_robot.hpp"

namespace orbit::control {
namespace {

class RowsFiniteDifference : public ::testing::Test {
 protected:
  RobotModel model_ = test::youbot_robot_model();
  std::mt19937_64 rng_{20261213};

  RobotState random_state() {
    RobotState s;
    for (int i = 0; i < kArmJoints; ++i) {
      const auto& j = model_.arm.joints[i];
      std::uniform_real_distribution<double> u(j.lower + 0.05, j.upper - 0.05);
      s.q(i) = u(rng_);
    }
    std::uniform_real_distribution<double> xy(-2.0, 2.0);
    std::uniform_real_distribution<double> th(-3.1, 3.1);
    s.base = {xy(rng_), xy(rng_), th(rng_)};
    return s;
  }

  // Checks gradient(s)·e_i against (f(s + h e_i) − f(s − h e_i)) / 2h for every direction i.
  void expect_gradient(const RobotState& s, const std::function<RowValue(const KinematicState&)>& f,
                       double tol = 1e-6) {
    KinematicState ks;
    compute_kinematic_state(model_, s, ks);
    const RowValue row = f(ks);
    constexpr double h = 1e-6;
    for (int i = 0; i < kDofs; ++i) {
      const ControlVector e = ControlVector::Unit(i);
      KinematicState kp, km;
      compute_kinematic_state(model_, advance(s, e, h), kp);
      compute_kinematic_state(model_, advance(s, e, -h), km);
      const double fd = (f(kp).value - f(km).value) / (2.0 * h);
      EXPECT_NEAR(row.gradient(i), fd, tol) << "direction " << i;
    }
  }
};

TEST_F(RowsFiniteDifference, ObjectDistanceBearingAndRoll) {
  for (int n = 0; n < 300; ++n) {
    const RobotState s = random_state();
    KinematicState ks;
    compute_kinematic_state(model_, s, ks);
    // A pivot about half a metre in front of the camera, off-axis.
    std::uniform_real_distribution<double> off(-0.2, 0.2);
    const Eigen::Vector3d p_o = ks.T_w_e * Eigen::Vector3d(0.5, off(rng_), off(rng_));
    expect_gradient(s, [&](const KinematicState& k) { return object_distance(k, p_o); });
    expect_gradient(s, [&](const KinematicState& k) { return object_bearing(k, p_o)[0]; });
    expect_gradient(s, [&](const KinematicState& k) { return object_bearing(k, p_o)[1]; });
    expect_gradient(s, [&](const KinematicState& k) { return line_of_sight_roll(k); });
  }
}

TEST_F(RowsFiniteDifference, CameraTwistRowsMatchCameraMotion) {
  // Rows 0-2: the camera origin's velocity in {e}; rows 3-5: {e}'s angular velocity in {e}
  // (from the rotation increment R(t)ᵀ R(t + h) ≈ I + h [ω_e]×).
  for (int n = 0; n < 200; ++n) {
    const RobotState s = random_state();
    KinematicState ks;
    compute_kinematic_state(model_, s, ks);
    const auto rows = camera_twist_rows(ks);
    constexpr double h = 1e-6;
    for (int i = 0; i < kDofs; ++i) {
      KinematicState kp, km;
      compute_kinematic_state(model_, advance(s, ControlVector::Unit(i), h), kp);
      compute_kinematic_state(model_, advance(s, ControlVector::Unit(i), -h), km);
      const Eigen::Matrix3d R_t = ks.T_w_e.linear().transpose();
      const Eigen::Vector3d v_e =
          R_t * (kp.T_w_e.translation() - km.T_w_e.translation()) / (2.0 * h);
      const Eigen::Matrix3d dR = R_t * (kp.T_w_e.linear() - km.T_w_e.linear()) / (2.0 * h);
      const Eigen::Vector3d w_e(dR(2, 1), dR(0, 2), dR(1, 0));
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(rows(k, i), v_e(k), 1e-6);
        EXPECT_NEAR(rows(3 + k, i), w_e(k), 1e-6);
      }
    }
  }
}

TEST_F(RowsFiniteDifference, AltitudeOfCameraAndFingertip) {
  for (int n = 0; n < 300; ++n) {
    const RobotState s = random_state();
    const Eigen::Vector3d camera = model_.arm.link5_to_camera.translation();
    const Eigen::Vector3d tip(0.0, 0.0, 0.09);
    expect_gradient(s, [&](const KinematicState& k) { return point_altitude(k, camera); });
    expect_gradient(s, [&](const KinematicState& k) { return point_altitude(k, tip); });
  }
}

TEST_F(RowsFiniteDifference, BaseToCircleAndPolygonDistance) {
  const double hx = 0.29, hy = 0.19;
  std::uniform_real_distribution<double> around(-1.5, 1.5);
  std::uniform_real_distribution<double> yaw(-3.0, 3.0);
  for (int n = 0; n < 500; ++n) {
    const RobotState s = random_state();
    const Eigen::Vector2d c(s.base.x + around(rng_), s.base.y + around(rng_));
    expect_gradient(
        s, [&](const KinematicState& k) { return base_circle_distance(k.base, hx, hy, c, 0.1); });
    const ConvexPolygon square = square_polygon(c, 0.1, yaw(rng_));
    expect_gradient(
        s, [&](const KinematicState& k) { return base_polygon_distance(k.base, hx, hy, square); });
  }
}

TEST(FootprintDistance, RectangleSignedDistanceExactValues) {
  // Outside a face, outside a corner, inside near a face, on the boundary.
  EXPECT_NEAR(rectangle_signed_distance(0.3, 0.2, {1.0, 0.0}).distance, 0.7, 1e-15);
  const auto corner = rectangle_signed_distance(0.3, 0.2, {0.6, -0.6});
  EXPECT_NEAR(corner.distance, 0.5, 1e-15);
  EXPECT_NEAR(corner.normal.x(), 0.6, 1e-15);
  EXPECT_NEAR(corner.normal.y(), -0.8, 1e-15);
  const auto inside = rectangle_signed_distance(0.3, 0.2, {0.0, -0.15});
  EXPECT_NEAR(inside.distance, -0.05, 1e-15);
  EXPECT_EQ(inside.normal, Eigen::Vector2d(0.0, -1.0));
  EXPECT_NEAR(rectangle_signed_distance(0.3, 0.2, {0.3, 0.1}).distance, 0.0, 1e-15);
}

TEST(FootprintDistance, PolygonSignedDistanceMatchesRectangle) {
  // An axis-aligned square as a polygon must agree with the rectangle formula everywhere.
  const ConvexPolygon sq = square_polygon({0.0, 0.0}, 0.25, 0.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 10000; ++n) {
    const Eigen::Vector2d p(u(rng), u(rng));
    const auto a = polygon_signed_distance(sq, p);
    const auto b = rectangle_signed_distance(0.25, 0.25, p);
    ASSERT_NEAR(a.distance, b.distance, 1e-12) << p.transpose();
  }
}

TEST(FootprintDistance, BaseToSquareIsTheTrueGap) {
  // Base at the origin facing +x, footprint 0.58 x 0.38; a 0.2 m cube turned 45° ahead of it.
  // Its nearest vertex points at the front face: gap = x_c − 0.1·√2 − 0.29.
  const ConvexPolygon sq = square_polygon({1.0, 0.0}, 0.1, 0.7853981633974483);
  const RowValue row = base_polygon_distance({0.0, 0.0, 0.0}, 0.29, 0.19, sq);
  EXPECT_NEAR(row.value, 1.0 - 0.1 * std::sqrt(2.0) - 0.29, 1e-12);
  EXPECT_NEAR(row.gradient(kArmJoints), -1.0, 1e-12);  // driving forward closes the gap
  // A square beside a base corner: the base corner is the witness.
  const ConvexPolygon side = square_polygon({0.29 + 0.1 + 0.3, 0.19 + 0.1 + 0.4}, 0.1, 0.0);
  EXPECT_NEAR(base_polygon_distance({0.0, 0.0, 0.0}, 0.29, 0.19, side).value, 0.5, 1e-12);
}

}  // namespace
}  // namespace orbit::control
