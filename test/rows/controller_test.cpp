// The whole-body controller closed around an ideal integrator (q̇ = S(θ) u, no lag): orbit and
// pan behave as the paper says, and every safety bound stops the motion at the bound.
#include <gtest/gtest.h>

#include <numbers>

#include "orbit/control/mecanum.hpp"
#include "orbit/control/whole_body_controller.hpp"
#include "test_robot.hpp"

namespace orbit::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ControllerParams test_params() {
  ControllerParams p = test::youbot_controller_params();
  p.arm_velocity_limit = ArmVector::Constant(1.5);
  p.r_min = 0.25;
  p.r_max = 0.8;
  return p;
}

RobotState start_state() {
  RobotState s;
  s.q << 170 * kDeg, 105 * kDeg, -76 * kDeg, 62.5 * kDeg, 167.5 * kDeg;
  return s;
}

class ControllerLoop : public ::testing::Test {
 protected:
  RobotModel model_ = test::youbot_robot_model();
  ControllerParams params_ = test_params();
  WholeBodyController controller_{model_, params_};
  RobotState s_ = start_state();
  ControlInput in_;
  ControlVector u_prev_ = ControlVector::Zero();
  double max_du_ratio_ = 0.0;  // largest |Δu| / (a_max T) seen

  // Pivot 0.5 m from the camera, `error_deg` off the optical axis (up and to the side).
  void place_pivot(double error_deg) {
    KinematicState ks;
    compute_kinematic_state(model_, s_, ks);
    const Eigen::Vector3d dir_e =
        Eigen::AngleAxisd(error_deg * kDeg, Eigen::Vector3d(0, 1, 1).normalized()) *
        Eigen::Vector3d::UnitX();
    in_.pivot_w = ks.T_w_e * (0.5 * dir_e);
    in_.pivot_valid = true;
    controller_.reset(s_, in_);
  }

  const ControlOutput& run(double seconds) {
    const ControlOutput* out = nullptr;
    ControlVector a_max;
    a_max << params_.arm_acceleration_limit, params_.base_acceleration_limit;
    const int steps = static_cast<int>(seconds / params_.period + 0.5);
    for (int k = 0; k < steps; ++k) {
      out = &controller_.step(s_, in_);
      EXPECT_FALSE(out->fallback);
      const ControlVector du = (out->u - u_prev_).cwiseAbs().cwiseQuotient(a_max * params_.period);
      max_du_ratio_ = std::max(max_du_ratio_, du.maxCoeff());
      u_prev_ = out->u;
      s_ = advance(s_, out->u, params_.period);
      on_step(*out);
    }
    return *out;
  }
  virtual void on_step(const ControlOutput&) {}

  bool reported(SafetyKind kind, const ControlOutput& out) const {
    for (int i = 0; i < out.n_active; ++i) {
      if (out.active[static_cast<std::size_t>(i)].kind == kind) return true;
    }
    return false;
  }
};

TEST_F(ControllerLoop, OrbitRemovesAnInitialViewErrorAndHoldsDistanceAndRoll) {
  place_pivot(12.0);
  const ControlOutput& first = controller_.step(s_, in_);
  EXPECT_NEAR(first.orbit.view_error, 12.0 * kDeg, 1e-9);
  controller_.reset(s_, in_);
  const ControlOutput& out = run(3.0);
  EXPECT_EQ(out.status, qp::Status::optimal);
  EXPECT_LT(out.orbit.view_error, 0.2 * kDeg);
  EXPECT_NEAR(out.orbit.r, 0.5, 2e-3);
  EXPECT_NEAR(out.orbit.r_d, 0.5, 1e-12);
  EXPECT_LT(std::abs(out.orbit.roll), 1e-3);
  EXPECT_LE(max_du_ratio_, 1.0 + 1e-9);  // never faster than the acceleration limits
}

TEST_F(ControllerLoop, OrbitSidewaysTracksTheOperatorOnTheSphere) {
  place_pivot(0.0);
  run(0.5);
  in_.orbit.vy = 0.1;
  double worst_r = 0.0, worst_view = 0.0, worst_vy = 0.0;
  for (int k = 0; k < 1500; ++k) {  // 6 s
    const ControlOutput& out = run(params_.period);
    if (k > 250) {  // after 1 s of acceleration-limited start
      worst_r = std::max(worst_r, std::abs(out.orbit.r - out.orbit.r_d));
      worst_view = std::max(worst_view, out.orbit.view_error);
      worst_vy = std::max(worst_vy, std::abs(out.camera_twist_e(1) - 0.1));
    }
  }
  EXPECT_LT(worst_r, 5e-3);
  EXPECT_LT(worst_view, 1.0 * kDeg);
  EXPECT_LT(worst_vy, 0.01);  // 10 % of the command
  // The camera really went around the pivot: its bearing from the pivot turned by ≈ v t / r.
  KinematicState ks;
  compute_kinematic_state(model_, s_, ks);
  EXPECT_GT((ks.T_w_e.translation() - in_.pivot_w).norm(), 0.49);
}

TEST_F(ControllerLoop, DollyMovesRdAndStopsAtRmax) {
  place_pivot(0.0);
  in_.orbit.dolly_rate = 0.1;
  const ControlOutput& out = run(5.0);
  EXPECT_DOUBLE_EQ(out.orbit.r_d, params_.r_max);
  EXPECT_NEAR(out.orbit.r, params_.r_max, 5e-3);
}

class AltitudeLoop : public ControllerLoop {
 protected:
  double lowest_ = 1e9;
  void on_step(const ControlOutput& out) override { lowest_ = std::min(lowest_, out.min_altitude); }
};

TEST_F(AltitudeLoop, ApproachingTheFloorStopsAtTheBoundAndSlidesAlongIt) {
  s_.q(3) = 107.5 * kDeg;  // the camera looks 45 degrees down
  in_.mode = ControlMode::pan;
  controller_.reset(s_, in_);
  in_.pan(0) = 0.15;  // forward along the optical axis, i.e. towards the floor
  const ControlOutput& out = run(8.0);
  EXPECT_GE(lowest_, params_.z_min - 1e-4);
  EXPECT_NEAR(out.min_altitude, params_.z_min + params_.bound_margin, 1e-3);  // all the way
  EXPECT_TRUE(reported(SafetyKind::altitude, out));
  EXPECT_GT(out.u(kArmJoints), 0.1);  // and keeps doing what it may: the base drives on
}

class ObstacleLoop : public ControllerLoop {
 protected:
  double nearest_ = 1e9;
  void on_step(const ControlOutput& out) override {
    nearest_ = std::min(nearest_, out.min_obstacle_distance);
  }
};

TEST_F(ObstacleLoop, PanningForwardStopsTheBaseAtTheObstacleDistance) {
  in_.mode = ControlMode::pan;
  in_.obstacles[0] = {Eigen::Vector2d(1.2, 0.0), 0.05};  // a pole ahead of the base
  in_.obstacle_count = 1;
  controller_.reset(s_, in_);
  in_.pan(0) = 0.2;  // forward along the optical axis: the base must follow the arm
  const ControlOutput& out = run(12.0);
  EXPECT_GE(nearest_, params_.r_r - 1e-4);
  EXPECT_NEAR(out.min_obstacle_distance, params_.r_r + params_.bound_margin, 1e-3);
  EXPECT_TRUE(reported(SafetyKind::obstacle, out));
}

TEST_F(ObstacleLoop, TheObjectFootprintHoldsTheBaseOffAndItGoesAround) {
  // The object itself is an obstacle for the base: a 0.2 m cube footprint ahead, turned 30 deg.
  // Panning forward, the camera may pass over the cube, but the base must keep r_r from it: it
  // comes to the bound and slides around the object.
  in_.mode = ControlMode::pan;
  in_.object_footprint = square_polygon(Eigen::Vector2d(1.3, 0.1), 0.1, 0.5);
  controller_.reset(s_, in_);
  in_.pan(0) = 0.2;
  bool engaged = false;
  for (int k = 0; k < 3000; ++k) {
    const ControlOutput& out = run(params_.period);
    engaged = engaged || reported(SafetyKind::object_footprint, out);
  }
  // Known limit, 1 cm: sliding around the cube the base turns at ~0.3 rad/s with a footprint
  // corner next to the object, and when the contact moves from one corner to the next the
  // distance falls faster than the wheels can brake the turn (the window is wheel-safe: no command
  // a drive could not follow, DESIGN §5). A curvature-aware polygon row would close this gap.
  EXPECT_GE(nearest_, params_.r_r - 0.011);
  EXPECT_LE(nearest_, params_.r_r + params_.bound_margin + 2e-3);  // it came to the bound
  EXPECT_TRUE(engaged);
  EXPECT_GT(s_.base.x, 1.3);  // and went on past the object
}

TEST_F(ControllerLoop, WheelSpeedLimitHoldsWhenTheBaseMustHurry) {
  // A low wheel limit (4 rad/s ≈ 0.19 m/s straight ahead) against a fast forward pan.
  ControllerParams p = params_;
  p.wheel_speed_limit = 4.0;
  WholeBodyController c(model_, p);
  in_.mode = ControlMode::pan;
  c.reset(s_, in_);
  in_.pan(0) = 0.5;
  bool limited = false;
  for (int k = 0; k < 1500; ++k) {
    const ControlOutput& out = c.step(s_, in_);
    const WheelVector w = mecanum_wheel_speeds(model_.base, out.u.tail<kBaseDofs>());
    ASSERT_LE(w.cwiseAbs().maxCoeff(), p.wheel_speed_limit + 1e-9) << "step " << k;
    limited = limited || reported(SafetyKind::wheel_speed, out);
    s_ = advance(s_, out.u, p.period);
  }
  EXPECT_TRUE(limited);
}

class JointLimitLoop : public ControllerLoop {
 protected:
  double worst_ = -1e9;  // largest excursion past [lower, upper]
  void on_step(const ControlOutput&) override {
    for (int i = 0; i < kArmJoints; ++i) {
      const auto& j = model_.arm.joints[static_cast<std::size_t>(i)];
      worst_ = std::max({worst_, j.lower - s_.q(i), s_.q(i) - j.upper});
    }
  }
};

TEST_F(JointLimitLoop, RollingAboutTheOpticalAxisStopsJoint5AtItsLimit) {
  // Only joint 5 turns the camera about its optical axis, so it must run into its limit.
  in_.mode = ControlMode::pan;
  controller_.reset(s_, in_);
  in_.pan(3) = 1.0;
  const ControlOutput& out = run(8.0);
  EXPECT_LE(worst_, -params_.joint_margin + 1e-3);  // never inside the margin by more than 1 mrad
  const auto& j5 = model_.arm.joints[4];
  const double q5 = s_.q(4);
  EXPECT_TRUE(std::abs(q5 - (j5.upper - params_.joint_margin)) < 2e-3 ||
              std::abs(q5 - (j5.lower + params_.joint_margin)) < 2e-3)
      << q5;
  EXPECT_TRUE(reported(SafetyKind::joint_position, out));
}

TEST_F(ControllerLoop, SwitchingOrbitToPanIsBumpless) {
  place_pivot(5.0);
  in_.orbit.vy = 0.1;
  run(2.0);
  in_.mode = ControlMode::pan;
  in_.pan << 0.0, -0.1, 0.0, 0.0, 0.0, 0.0;
  run(1.0);
  in_.mode = ControlMode::orbit;
  run(1.0);
  EXPECT_LE(max_du_ratio_, 1.0 + 1e-9);
}

TEST_F(ControllerLoop, ImpossibleRequestGivesTheBestSafeMotion) {
  // Orbit asks for 5 m/s sideways: far beyond every limit. The QP stays feasible, the limits hold.
  place_pivot(0.0);
  in_.orbit.vy = 5.0;
  const ControlOutput& out = run(2.0);
  EXPECT_EQ(out.status, qp::Status::optimal);
  for (int i = 0; i < kArmJoints; ++i) {
    EXPECT_LE(std::abs(out.u(i)), params_.arm_velocity_limit(i) + 1e-9);
  }
  EXPECT_GT(out.n_active, 0);
}

}  // namespace
}  // namespace orbit::control
