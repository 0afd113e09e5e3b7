// Configuration checks: the offending joint and what is wrong with it are reported.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "orbit/control/configuration_check.hpp"
#include "youbot_test_model.hpp"

namespace orbit::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ArmVector mid(const ArmModel& m) {
  ArmVector q;
  for (int i = 0; i < kArmJoints; ++i) {
    q[i] = 0.5 * (m.joints[static_cast<std::size_t>(i)].lower +
                  m.joints[static_cast<std::size_t>(i)].upper);
  }
  return q;
}

class ConfigurationCheck : public ::testing::Test {
 protected:
  ArmModel model_ = test::youbot_arm_model();
};

class ConfigurationCheckJoint : public ::testing::TestWithParam<int> {
 protected:
  ArmModel model_ = test::youbot_arm_model();
};

TEST_F(ConfigurationCheck, MidRangeAndExactLimitsAreFine) {
  EXPECT_TRUE(check_arm_configuration(model_, mid(model_)).ok());
  ArmVector lo, hi;
  for (int i = 0; i < kArmJoints; ++i) {
    lo[i] = model_.joints[static_cast<std::size_t>(i)].lower;
    hi[i] = model_.joints[static_cast<std::size_t>(i)].upper;
  }
  EXPECT_TRUE(check_arm_configuration(model_, lo).ok());
  EXPECT_TRUE(check_arm_configuration(model_, hi).ok());
  const ConfigurationStatus s = check_arm_configuration(model_, mid(model_));
  EXPECT_EQ(s.issue, ConfigurationIssue::kNone);
  EXPECT_EQ(s.joint, -1);
}

TEST_P(ConfigurationCheckJoint, EachJointReportsNaNInfAndBothLimits) {
  const int i = GetParam();
  const ArmJointModel& j = model_.joints[static_cast<std::size_t>(i)];
  const auto check = [&](double value, ConfigurationIssue expected) {
    ArmVector q = mid(model_);
    q[i] = value;
    const ConfigurationStatus s = check_arm_configuration(model_, q);
    EXPECT_FALSE(s.ok()) << "value " << value;
    EXPECT_EQ(s.issue, expected) << "value " << value << ": " << to_string(s.issue);
    EXPECT_EQ(s.joint, i) << "value " << value;
  };
  check(kNaN, ConfigurationIssue::kNotFinite);
  check(kInf, ConfigurationIssue::kNotFinite);
  check(-kInf, ConfigurationIssue::kNotFinite);
  check(j.lower - 1e-9, ConfigurationIssue::kBelowLower);
  check(j.upper + 1e-9, ConfigurationIssue::kAboveUpper);
  check(j.lower - 3.0, ConfigurationIssue::kBelowLower);
  check(j.upper + 3.0, ConfigurationIssue::kAboveUpper);
}

INSTANTIATE_TEST_SUITE_P(, ConfigurationCheckJoint, ::testing::Range(0, kArmJoints));

TEST_F(ConfigurationCheck, ToleranceAllowsSmallOvershootOnly) {
  ArmVector q = mid(model_);
  q[2] = model_.joints[2].upper + 0.005;
  EXPECT_TRUE(check_arm_configuration(model_, q, 0.01).ok());
  EXPECT_EQ(check_arm_configuration(model_, q, 0.001).issue, ConfigurationIssue::kAboveUpper);
  q[2] = model_.joints[2].lower - 0.005;
  EXPECT_TRUE(check_arm_configuration(model_, q, 0.01).ok());
  EXPECT_EQ(check_arm_configuration(model_, q, 0.001).issue, ConfigurationIssue::kBelowLower);
  // NaN is never tolerated.
  q[2] = kNaN;
  EXPECT_EQ(check_arm_configuration(model_, q, 1e9).issue, ConfigurationIssue::kNotFinite);
}

TEST_F(ConfigurationCheck, FirstOffendingJointIsReported) {
  ArmVector q = mid(model_);
  q[3] = kNaN;
  q[1] = model_.joints[1].upper + 1.0;
  const ConfigurationStatus s = check_arm_configuration(model_, q);
  EXPECT_EQ(s.joint, 1);
  EXPECT_EQ(s.issue, ConfigurationIssue::kAboveUpper);
}

TEST_F(ConfigurationCheck, IssuesHaveNames) {
  EXPECT_EQ(std::string(to_string(ConfigurationIssue::kNone)), "ok");
  EXPECT_EQ(std::string(to_string(ConfigurationIssue::kNotFinite)), "not finite");
  EXPECT_EQ(std::string(to_string(ConfigurationIssue::kBelowLower)), "below lower limit");
  EXPECT_EQ(std::string(to_string(ConfigurationIssue::kAboveUpper)), "above upper limit");
}

TEST(ConfigurationCheckBase, BasePoseMustBeFinite) {
  EXPECT_TRUE(base_pose_valid(BasePose{1.0, -2.0, 12.0}));  // any heading is a heading
  EXPECT_FALSE(base_pose_valid(BasePose{kNaN, 0.0, 0.0}));
  EXPECT_FALSE(base_pose_valid(BasePose{0.0, kInf, 0.0}));
  EXPECT_FALSE(base_pose_valid(BasePose{0.0, 0.0, -kInf}));
  EXPECT_FALSE(base_pose_valid(BasePose{0.0, 0.0, kNaN}));
}

TEST(ConfigurationCheckBase, MecanumModelMustBeUsable) {
  EXPECT_TRUE(mecanum_model_valid(MecanumModel{0.0475, 0.235, 0.15}));
  EXPECT_FALSE(mecanum_model_valid(MecanumModel{}));  // the loader's all-zero default
  EXPECT_FALSE(mecanum_model_valid(MecanumModel{-0.0475, 0.235, 0.15}));
  EXPECT_FALSE(mecanum_model_valid(MecanumModel{0.0475, 0.0, 0.0}));
  EXPECT_FALSE(mecanum_model_valid(MecanumModel{0.0475, -0.3, 0.35}));
  EXPECT_FALSE(mecanum_model_valid(MecanumModel{kNaN, 0.235, 0.15}));
  EXPECT_FALSE(mecanum_model_valid(MecanumModel{0.0475, kInf, 0.15}));
}

}  // namespace
}  // namespace orbit::control
