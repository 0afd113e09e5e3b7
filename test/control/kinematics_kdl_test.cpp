// Arm forward kinematics and Jacobian against orocos-kdl on config/youbot.urdf (parsed by the
// ROS kdl_parser): an independent implementation of the same chain, fed by the URDF file rather
// than by the hand-typed test model.
#include <gtest/gtest.h>

#include <iomanip>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <sstream>
#include <string>

#include "orbit/control/arm_kinematics.hpp"
#include "youbot_test_model.hpp"

namespace orbit::control {
namespace {

constexpr int kSamples = 1000;
constexpr unsigned kSeed = 20260413;
constexpr double kTol = 1e-9;

Eigen::Isometry3d to_eigen(const KDL::Frame& f) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    T.translation()[r] = f.p(r);
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = f.M(r, c);
  }
  return T;
}

std::string sci(double v) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(2) << v;
  return os.str();
}

double rotation_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

class KinematicsKdl : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string urdf = std::string(ORBIT_SOURCE_DIR) + "/config/youbot.urdf";
    ASSERT_TRUE(kdl_parser::treeFromFile(urdf, tree_)) << urdf;
    ASSERT_TRUE(tree_.getChain("base_link", "arm_link_5", to_link5_));
    ASSERT_TRUE(tree_.getChain("base_link", "gripper_palm_link", to_palm_));
    ASSERT_TRUE(tree_.getChain("base_link", "wrist_camera", to_camera_));
    ASSERT_EQ(to_link5_.getNrOfJoints(), 5u);
    ASSERT_EQ(to_camera_.getNrOfJoints(), 5u);
    // arm_link_0 (fixed), arm_link_1..5: segment k+1 ends at arm_link_k.
    ASSERT_EQ(to_link5_.getNrOfSegments(), 6u);
    for (unsigned s = 1; s < to_link5_.getNrOfSegments(); ++s) {
      ASSERT_EQ(to_link5_.getSegment(s).getJoint().getName(), "arm_joint_" + std::to_string(s));
    }
  }

  // Uniform within the model limits; deterministic.
  ArmVector random_q() {
    ArmVector q;
    for (int i = 0; i < kArmJoints; ++i) {
      const ArmJointModel& j = model_.joints[static_cast<std::size_t>(i)];
      q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng_);
    }
    return q;
  }

  static KDL::JntArray to_kdl(const ArmVector& q) {
    KDL::JntArray j(kArmJoints);
    for (int i = 0; i < kArmJoints; ++i) j(static_cast<unsigned>(i)) = q[i];
    return j;
  }

  KDL::Tree tree_;
  KDL::Chain to_link5_, to_palm_, to_camera_;
  ArmModel model_ = test::youbot_arm_model();
  std::mt19937_64 rng_{kSeed};
};

TEST_F(KinematicsKdl, EveryLinkPalmAndCameraMatchAtRandomConfigurations) {
  KDL::ChainFkSolverPos_recursive fk_link(to_link5_), fk_palm(to_palm_), fk_camera(to_camera_);
  ArmWorkspace ws;
  double worst_p = 0.0, worst_r = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const ArmVector q = random_q();
    arm_forward_kinematics(model_, q, ws);
    const KDL::JntArray qk = to_kdl(q);
    KDL::Frame f;
    for (int k = 0; k < kArmJoints; ++k) {
      ASSERT_GE(fk_link.JntToCart(qk, f, k + 2), 0);
      const Eigen::Isometry3d T = to_eigen(f);
      const auto& mine = ws.link[static_cast<std::size_t>(k)];
      worst_p = std::max(worst_p, (mine.translation() - T.translation()).norm());
      worst_r = std::max(worst_r, rotation_error(mine.linear(), T.linear()));
      ASSERT_LE((mine.translation() - T.translation()).norm(), kTol)
          << "link " << k + 1 << " n " << n;
      ASSERT_LE(rotation_error(mine.linear(), T.linear()), kTol) << "link " << k + 1 << " n " << n;
      // The joint axis in base_link: KDL keeps it in the parent segment's frame (arm_link_k).
      KDL::Frame parent;
      ASSERT_GE(fk_link.JntToCart(qk, parent, k + 1), 0);
      const KDL::Vector a =
          parent.M * to_link5_.getSegment(static_cast<unsigned>(k + 1)).getJoint().JointAxis();
      const Eigen::Vector3d ak(a.x(), a.y(), a.z());
      ASSERT_LE((ws.axis[static_cast<std::size_t>(k)] - ak).norm(), kTol) << "axis " << k + 1;
    }
    ASSERT_GE(fk_palm.JntToCart(qk, f), 0);
    ASSERT_LE((ws.palm.translation() - to_eigen(f).translation()).norm(), kTol);
    ASSERT_LE(rotation_error(ws.palm.linear(), to_eigen(f).linear()), kTol);
    ASSERT_GE(fk_camera.JntToCart(qk, f), 0);
    ASSERT_LE((ws.camera.translation() - to_eigen(f).translation()).norm(), kTol) << "n " << n;
    ASSERT_LE(rotation_error(ws.camera.linear(), to_eigen(f).linear()), kTol) << "n " << n;
  }
  RecordProperty("worst_position_error_m", sci(worst_p));
  RecordProperty("worst_rotation_error_rad", sci(worst_r));
}

TEST_F(KinematicsKdl, CameraJacobianMatchesWithReferencePointMoved) {
  KDL::ChainJntToJacSolver jac_link5(to_link5_), jac_camera(to_camera_);
  KDL::ChainFkSolverPos_recursive fk_link5(to_link5_);
  ArmWorkspace ws;
  ArmJacobian J;
  KDL::Jacobian Jk(kArmJoints), Jc(kArmJoints);
  double worst = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const ArmVector q = random_q();
    arm_forward_kinematics(model_, q, ws);
    arm_camera_jacobian(ws, J);
    const KDL::JntArray qk = to_kdl(q);
    // KDL's Jacobian refers to the chain tip (arm_link_5 origin), in base axes; move its
    // reference point to the camera origin.
    ASSERT_GE(jac_link5.JntToJac(qk, Jk), 0);
    KDL::Frame f5;
    ASSERT_GE(fk_link5.JntToCart(qk, f5), 0);
    const Eigen::Vector3d d = ws.camera.translation() - to_eigen(f5).translation();
    Jk.changeRefPoint(KDL::Vector(d.x(), d.y(), d.z()));
    // Independent second route: the chain that ends at wrist_camera.
    ASSERT_GE(jac_camera.JntToJac(qk, Jc), 0);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < kArmJoints; ++c) {
        worst = std::max(
            worst, std::abs(J(r, c) - Jk(static_cast<unsigned>(r), static_cast<unsigned>(c))));
        ASSERT_NEAR(J(r, c), Jk(static_cast<unsigned>(r), static_cast<unsigned>(c)), kTol)
            << r << "," << c << " n " << n;
        ASSERT_NEAR(J(r, c), Jc(static_cast<unsigned>(r), static_cast<unsigned>(c)), kTol)
            << r << "," << c << " n " << n;
      }
    }
  }
  RecordProperty("worst_jacobian_error", sci(worst));
}

TEST_F(KinematicsKdl, JacobianOfAnArbitraryPointOnLink5Matches) {
  KDL::ChainJntToJacSolver jac_link5(to_link5_);
  ArmWorkspace ws;
  ArmJacobian J;
  KDL::Jacobian Jk(kArmJoints);
  std::uniform_real_distribution<double> offset(-0.2, 0.2);
  for (int n = 0; n < kSamples; ++n) {
    const ArmVector q = random_q();
    const Eigen::Vector3d p_l5(offset(rng_), offset(rng_), offset(rng_));
    arm_forward_kinematics(model_, q, ws);
    const Eigen::Vector3d p_b = ws.link[4] * p_l5;
    arm_jacobian(ws, p_b, J);
    ASSERT_GE(jac_link5.JntToJac(to_kdl(q), Jk), 0);
    const Eigen::Vector3d d = p_b - ws.link[4].translation();
    Jk.changeRefPoint(KDL::Vector(d.x(), d.y(), d.z()));
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < kArmJoints; ++c) {
        ASSERT_NEAR(J(r, c), Jk(static_cast<unsigned>(r), static_cast<unsigned>(c)), kTol)
            << r << "," << c << " n " << n;
      }
    }
  }
}

}  // namespace
}  // namespace orbit::control
