// Every Jacobian against central finite differences of the forward kinematics, and the wrist
// camera's frame convention in the pose that defines it.
#include <gtest/gtest.h>

#include <algorithm>
#include <iomanip>
#include <random>
#include <sstream>

#include "orbit/control/arm_kinematics.hpp"
#include "orbit/control/whole_body.hpp"
#include "youbot_test_model.hpp"

namespace orbit::control {
namespace {

constexpr int kSamples = 200;
constexpr unsigned kSeed = 7411;
constexpr double kStep = 1e-6;
constexpr double kTol = 1e-6;
constexpr double kHeight = 0.0815;

// Rotation vector w with exp([w]) = R.
Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// State x = (q, base x, y, theta); the pose of a point fixed on arm_link_5 in the world.
struct PointPose {
  Eigen::Vector3d p_w;
  Eigen::Matrix3d R_w;  // orientation of arm_link_5 in the world
};

PointPose point_in_world(const ArmModel& model, const ArmVector& q, const BasePose& base,
                         const Eigen::Vector3d& p_l5) {
  ArmWorkspace ws;
  arm_forward_kinematics(model, q, ws);
  const Eigen::Isometry3d T_w_b = base_link_in_world(base, kHeight);
  return {T_w_b * (ws.link[4] * p_l5), T_w_b.linear() * ws.link[4].linear()};
}

// State derivative for u = e_j: arm joints move themselves; the base twist is in base axes, so
// (xd, yd) = R(theta) (vx, vy), thetad = wz.
void step_state(int j, double h, ArmVector& q, BasePose& base) {
  if (j < kArmJoints) {
    q[j] += h;
    return;
  }
  const double c = std::cos(base.theta), s = std::sin(base.theta);
  if (j == kArmJoints + 0) {
    base.x += h * c;
    base.y += h * s;
  } else if (j == kArmJoints + 1) {
    base.x -= h * s;
    base.y += h * c;
  } else {
    base.theta += h;
  }
}

// Central differences of (position, orientation) along u = e_j, in world axes.
Twist fd_column(const ArmModel& model, const ArmVector& q, const BasePose& base,
                const Eigen::Vector3d& p_l5, int j) {
  ArmVector qp = q, qm = q;
  BasePose bp = base, bm = base;
  step_state(j, kStep, qp, bp);
  step_state(j, -kStep, qm, bm);
  const PointPose a = point_in_world(model, qp, bp, p_l5);
  const PointPose b = point_in_world(model, qm, bm, p_l5);
  Twist t;
  t.head<3>() = (a.p_w - b.p_w) / (2.0 * kStep);
  t.tail<3>() = log_so3(a.R_w * b.R_w.transpose()) / (2.0 * kStep);
  return t;
}

class FdFixture : public ::testing::Test {
 protected:
  ArmVector random_q() {
    ArmVector q;
    for (int i = 0; i < kArmJoints; ++i) {
      const ArmJointModel& j = model_.joints[static_cast<std::size_t>(i)];
      q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng_);
    }
    return q;
  }
  BasePose random_base() {
    std::uniform_real_distribution<double> xy(-5.0, 5.0), th(-4.0, 4.0);
    return {xy(rng_), xy(rng_), th(rng_)};
  }
  Eigen::Vector3d random_point() {
    std::uniform_real_distribution<double> d(-0.15, 0.15);
    return {d(rng_), d(rng_), d(rng_)};
  }

  // Largest |J - FD| entry so far; reported as a test property (ctest --output-junit / gtest xml).
  double track(const Twist& difference) {
    const double e = difference.cwiseAbs().maxCoeff();
    worst_ = std::max(worst_, e);
    return e;
  }
  void TearDown() override {
    if (worst_ < 0.0) return;  // this test compared no columns
    std::ostringstream os;
    os << std::scientific << std::setprecision(2) << worst_;
    RecordProperty("worst_fd_error", os.str());
  }

  ArmModel model_ = test::youbot_arm_model();
  std::mt19937_64 rng_{kSeed};
  double worst_ = -1.0;
};

class KinematicsJacobianFd : public FdFixture {};
class WholeBodyJacobianFd : public FdFixture {};

TEST_F(KinematicsJacobianFd, ArmJacobianMatchesFiniteDifferences) {
  ArmWorkspace ws;
  ArmJacobian J;
  const BasePose origin{};  // base at the world origin: world axes = base axes
  for (int n = 0; n < kSamples; ++n) {
    const ArmVector q = random_q();
    arm_forward_kinematics(model_, q, ws);
    // The camera origin and a random point on arm_link_5.
    for (const Eigen::Vector3d& p_l5 :
         {Eigen::Vector3d(model_.link5_to_camera.translation()), random_point()}) {
      arm_jacobian(ws, ws.link[4] * p_l5, J);
      for (int c = 0; c < kArmJoints; ++c) {
        const Twist fd = fd_column(model_, q, origin, p_l5, c);
        ASSERT_LE(track(J.col(c) - fd), kTol) << "column " << c << " n " << n;
      }
    }
    arm_camera_jacobian(ws, J);
    for (int c = 0; c < kArmJoints; ++c) {
      const Twist fd = fd_column(model_, q, origin, model_.link5_to_camera.translation(), c);
      ASSERT_LE(track(J.col(c) - fd), kTol) << "camera column " << c;
    }
  }
}

TEST_F(WholeBodyJacobianFd, WorldJacobianMatchesFiniteDifferences) {
  ArmWorkspace ws;
  WholeBodyJacobian J;
  for (int n = 0; n < kSamples; ++n) {
    const ArmVector q = random_q();
    const BasePose base = random_base();
    const Eigen::Vector3d p_l5 = random_point();
    arm_forward_kinematics(model_, q, ws);
    whole_body_jacobian_world(ws, base, ws.link[4] * p_l5, J);
    for (int c = 0; c < kDofs; ++c) {
      const Twist fd = fd_column(model_, q, base, p_l5, c);
      ASSERT_LE(track(J.col(c) - fd), kTol) << "column " << c << " n " << n;
    }
    whole_body_camera_jacobian_world(ws, base, J);
    for (int c = 0; c < kDofs; ++c) {
      const Twist fd = fd_column(model_, q, base, model_.link5_to_camera.translation(), c);
      ASSERT_LE(track(J.col(c) - fd), kTol) << "camera column " << c;
    }
  }
}

TEST_F(WholeBodyJacobianFd, BaseJacobianIsTheWorldVelocityInBaseAxes) {
  ArmWorkspace ws;
  WholeBodyJacobian J;
  for (int n = 0; n < kSamples; ++n) {
    const ArmVector q = random_q();
    const BasePose base = random_base();
    const Eigen::Vector3d p_l5 = random_point();
    arm_forward_kinematics(model_, q, ws);
    whole_body_jacobian_base(ws, ws.link[4] * p_l5, J);
    const Eigen::Matrix3d R_t = base_rotation_in_world(base).transpose();
    for (int c = 0; c < kDofs; ++c) {
      const Twist fd = fd_column(model_, q, base, p_l5, c);
      Twist fd_b;
      fd_b << R_t * fd.head<3>(), R_t * fd.tail<3>();
      ASSERT_LE(track(J.col(c) - fd_b), kTol) << "column " << c << " n " << n;
    }
    WholeBodyJacobian Jc;
    whole_body_camera_jacobian_base(ws, Jc);
    whole_body_jacobian_base(ws, ws.camera.translation(), J);
    ASSERT_EQ(Jc, J);
  }
}

TEST_F(WholeBodyJacobianFd, BaseColumnsHaveTheDocumentedForm) {
  // Explicit numbers: a point at (1, 2, 3) in base_link. vx, vy translate it; wz about base z
  // moves it with e_z x p = (-2, 1, 0).
  ArmWorkspace ws;
  arm_forward_kinematics(model_, test::forward_pose(), ws);
  WholeBodyJacobian J;
  whole_body_jacobian_base(ws, Eigen::Vector3d(1, 2, 3), J);
  Twist vx, vy, wz;
  vx << 1, 0, 0, 0, 0, 0;
  vy << 0, 1, 0, 0, 0, 0;
  wz << -2, 1, 0, 0, 0, 1;
  EXPECT_EQ(J.col(5), vx);
  EXPECT_EQ(J.col(6), vy);
  EXPECT_EQ(J.col(7), wz);
  // Heading 90 deg: base vx moves the point along world +y.
  whole_body_jacobian_world(ws, BasePose{0.0, 0.0, std::numbers::pi / 2.0},
                            Eigen::Vector3d(1, 2, 3), J);
  EXPECT_NEAR(J(0, 5), 0.0, 1e-15);
  EXPECT_NEAR(J(1, 5), 1.0, 1e-15);
}

TEST(WholeBodyBasePose, BaseLinkInWorld) {
  const Eigen::Isometry3d T =
      base_link_in_world(BasePose{1.0, -2.0, std::numbers::pi / 2.0}, kHeight);
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1.0, -2.0, kHeight), 1e-15));
  // Base x points along world y at theta = 90 deg.
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
}

TEST(KinematicsCameraFrame, NaturalPoseLooksForwardWithImageUpUp) {
  // Arm stretched forward, gripper looking along base x: the camera's optical axis x is base +x,
  // camera y (image left) is base +y, camera z (image up) is base +z; the camera is above the
  // gripper axis and ahead of the palm along the approach direction.
  const ArmModel model = test::youbot_arm_model();
  ArmWorkspace ws;
  arm_forward_kinematics(model, test::forward_pose(), ws);
  const Eigen::Matrix3d R = ws.camera.linear();
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-12)) << R;
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d::UnitY(), 1e-12)) << R;
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12)) << R;
  // Gripper approach (link5 z) is the optical axis.
  EXPECT_TRUE(ws.link[4].linear().col(2).isApprox(R.col(0), 1e-12));
  const Eigen::Vector3d d = ws.camera.translation() - ws.palm.translation();
  EXPECT_NEAR(d.x(), 0.05, 1e-12);
  EXPECT_NEAR(d.z(), 0.045, 1e-12);
  EXPECT_NEAR(d.y(), 0.0, 1e-12);
  // Stretched forward: palm at arm_link_0 x + J1 x-offset + 0.033 + 0.155 + 0.135 + 0.130 in x,
  // and at the J2 height 0.046 + 0.096 + 0.019 in z (the -0.002 of J5 points up here).
  EXPECT_NEAR(ws.palm.translation().x(), 0.143 + 0.024 + 0.033 + 0.155 + 0.135 + 0.130, 1e-12);
  EXPECT_NEAR(ws.palm.translation().z(), 0.046 + 0.096 + 0.019 + 0.002, 1e-12);
}

}  // namespace
}  // namespace orbit::control
