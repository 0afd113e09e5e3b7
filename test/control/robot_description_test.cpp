// orbit::fw::load_robot_model on config/youbot.urdf (values = facts sheet) and on broken
// descriptions (refused with a message naming the element).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "orbit/fw/robot_description.hpp"

namespace orbit::fw {
namespace {

using control::RobotModel;

const std::string kUrdfPath = std::string(ORBIT_SOURCE_DIR) + "/config/youbot.urdf";

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

Eigen::Matrix3d rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Removes the text from `begin` up to and including the first `end` after it.
std::string cut(std::string text, const std::string& begin, const std::string& end) {
  const std::size_t a = text.find(begin);
  EXPECT_NE(a, std::string::npos) << begin;
  if (a == std::string::npos) return text;
  const std::size_t b = text.find(end, a);
  EXPECT_NE(b, std::string::npos) << end;
  if (b == std::string::npos) return text;
  text.erase(a, b + end.size() - a);
  return text;
}

// The ConfigError message of parsing `xml`, or "" if it was accepted.
std::string refusal(const std::string& xml) {
  try {
    (void)parse_robot_model(xml, "broken.urdf");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

struct ExpectedJoint {
  Eigen::Vector3d xyz;
  Eigen::Matrix3d R;
  Eigen::Vector3d axis;
  double lower, upper, effort;
};

TEST(RobotDescription, LoadsTheYoubotWithTheFactsSheetValues) {
  const RobotModel m = load_robot_model(kUrdfPath);
  const double tol = 1e-12;
  EXPECT_TRUE(m.arm.base_to_link0.translation().isApprox(Eigen::Vector3d(0.143, 0, 0.046), tol));
  EXPECT_TRUE(m.arm.base_to_link0.linear().isIdentity(tol));
  const Eigen::Vector3d zn = -Eigen::Vector3d::UnitZ(), y = Eigen::Vector3d::UnitY();
  const ExpectedJoint expected[] = {
      {{0.024, 0, 0.096}, rpy(0, 0, deg(170)), zn, 0.0, 5.8992, 9.5},
      {{0.033, 0, 0.019}, rpy(0, deg(-65), 0), y, 0.0, 2.7053, 9.5},
      {{0, 0, 0.155}, rpy(0, deg(146), 0), y, -5.1836, 0.0, 6.0},
      {{0, 0, 0.135}, rpy(0, deg(-102.5), 0), y, 0.0, 3.5779, 2.0},
      {{-0.002, 0, 0.130}, rpy(0, 0, deg(167.5)), zn, 0.0, 5.8469, 1.0},
  };
  for (int i = 0; i < control::kArmJoints; ++i) {
    const control::ArmJointModel& j = m.arm.joints[static_cast<std::size_t>(i)];
    const ExpectedJoint& e = expected[i];
    EXPECT_LE((j.origin.translation() - e.xyz).norm(), tol) << "arm_joint_" << i + 1;
    EXPECT_LE((j.origin.linear() - e.R).cwiseAbs().maxCoeff(), tol) << "arm_joint_" << i + 1;
    EXPECT_LE((j.axis - e.axis).norm(), tol) << "arm_joint_" << i + 1;
    EXPECT_DOUBLE_EQ(j.lower, e.lower) << "arm_joint_" << i + 1;
    EXPECT_DOUBLE_EQ(j.upper, e.upper) << "arm_joint_" << i + 1;
    EXPECT_DOUBLE_EQ(j.max_velocity, std::numbers::pi / 2.0) << "arm_joint_" << i + 1;
    EXPECT_DOUBLE_EQ(j.max_effort, e.effort) << "arm_joint_" << i + 1;
  }
  EXPECT_TRUE(m.arm.link5_to_palm.isApprox(Eigen::Isometry3d::Identity(), tol));
  // Camera: optical axis x = link5 z (the approach direction), image up z = link5 -x.
  const Eigen::Matrix3d Rc = m.arm.link5_to_camera.linear();
  EXPECT_LE((Rc.col(0) - Eigen::Vector3d::UnitZ()).norm(), tol);
  EXPECT_LE((Rc.col(1) - Eigen::Vector3d::UnitY()).norm(), tol);
  EXPECT_LE((Rc.col(2) + Eigen::Vector3d::UnitX()).norm(), tol);
  EXPECT_TRUE(m.arm.link5_to_camera.translation().isApprox(Eigen::Vector3d(-0.045, 0, 0.05), tol));

  EXPECT_DOUBLE_EQ(m.footprint.length, 0.580);
  EXPECT_DOUBLE_EQ(m.footprint.width, 0.380);
  EXPECT_TRUE(m.base_to_laser.translation().isApprox(Eigen::Vector3d(0.3, 0, -0.03), tol));
  EXPECT_TRUE(m.base_to_laser.linear().isIdentity(tol));
  EXPECT_NEAR(m.base_link_height, 0.0815, 1e-12);  // 0.034 + 0.0475
  // Mecanum parameters are the firmware config's job.
  EXPECT_EQ(m.base.wheel_radius, 0.0);
  EXPECT_EQ(m.base.lx, 0.0);
  EXPECT_EQ(m.base.ly, 0.0);
}

TEST(RobotDescription, FromAFileInATempDirectory) {
  const std::string path = ::testing::TempDir() + "orbit_robot_description_test.urdf";
  {
    std::ofstream out(path);
    out << replaced(read(kUrdfPath), "lower=\"0\" upper=\"3.5779\"",
                    "lower=\"3.5779\" upper=\"0\"");
  }
  try {
    (void)load_robot_model(path);
    ADD_FAILURE() << "accepted lower > upper";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find("joint 'arm_joint_4'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("lower"), std::string::npos) << msg;
  }
  std::remove(path.c_str());
}

TEST(RobotDescription, MissingFileIsRefused) {
  try {
    (void)load_robot_model("/nonexistent/youbot.urdf");
    ADD_FAILURE() << "accepted a missing file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/youbot.urdf: cannot open"),
              std::string::npos)
        << e.what();
  }
}

TEST(RobotDescription, NotAUrdfIsRefused) {
  EXPECT_NE(refusal("<robot name=\"x\"><joint/></robot>").find("broken.urdf: not a valid URDF"),
            std::string::npos);
}

class RobotDescriptionBroken : public ::testing::Test {
 protected:
  std::string good_ = read(kUrdfPath);
};

TEST_F(RobotDescriptionBroken, TheGoodOneIsAccepted) {
  EXPECT_EQ(refusal(good_), "");
}

TEST_F(RobotDescriptionBroken, MissingArmJoint) {
  // Renamed, so the tree stays connected and only the expected name is missing.
  const std::string msg = refusal(replaced(good_, "name=\"arm_joint_3\"", "name=\"elbow\""));
  EXPECT_NE(msg.find("joint 'arm_joint_3': missing"), std::string::npos) << msg;
}

TEST_F(RobotDescriptionBroken, LowerAboveUpper) {
  const std::string msg =
      refusal(replaced(good_, "lower=\"0\" upper=\"2.7053\"", "lower=\"2.7053\" upper=\"0\""));
  EXPECT_NE(msg.find("joint 'arm_joint_2'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lower 2.7053 must be < upper 0"), std::string::npos) << msg;
  // With the line of <joint name="arm_joint_2">.
  const std::size_t line_at = good_.find("<joint name=\"arm_joint_2\"");
  const int line = 1 + static_cast<int>(std::count(
                           good_.begin(), good_.begin() + static_cast<long>(line_at), '\n'));
  EXPECT_NE(msg.find("broken.urdf:" + std::to_string(line) + ": "), std::string::npos) << msg;
}

TEST_F(RobotDescriptionBroken, ZeroAxis) {
  const std::string xml = replaced(good_, "<axis xyz=\"0 1 0\"/>  <!-- MD arm.urdf.xacro L137 -->",
                                   "<axis xyz=\"0 0 0\"/>");
  const std::string msg = refusal(xml);
  EXPECT_NE(msg.find("arm_joint_3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis"), std::string::npos) << msg;
}

TEST_F(RobotDescriptionBroken, NonUnitAxis) {
  const std::string msg = refusal(replaced(
      good_, "<axis xyz=\"0 0 -1\"/>  <!-- MD arm.urdf.xacro L208 -->", "<axis xyz=\"0 0 -2\"/>"));
  EXPECT_NE(msg.find("joint 'arm_joint_5': axis (0 0 -2) is not a unit vector"), std::string::npos)
      << msg;
}

TEST_F(RobotDescriptionBroken, MissingWristCamera) {
  std::string xml = cut(good_, "<joint name=\"wrist_camera_joint\"", "</joint>");
  xml = replaced(xml, "<link name=\"wrist_camera\"/>", "");
  const std::string msg = refusal(xml);
  EXPECT_NE(msg.find("link 'wrist_camera': missing"), std::string::npos) << msg;
}

TEST_F(RobotDescriptionBroken, ContinuousArmJoint) {
  const std::string msg = refusal(replaced(good_, "name=\"arm_joint_1\" type=\"revolute\"",
                                           "name=\"arm_joint_1\" type=\"continuous\""));
  EXPECT_NE(msg.find("joint 'arm_joint_1': is continuous, expected revolute"), std::string::npos)
      << msg;
}

TEST_F(RobotDescriptionBroken, ZeroVelocityLimit) {
  const std::string msg =
      refusal(replaced(good_, "lower=\"0\" upper=\"5.8469\" velocity=\"1.5707963267948966\"",
                       "lower=\"0\" upper=\"5.8469\" velocity=\"0\""));
  EXPECT_NE(msg.find("joint 'arm_joint_5': limit velocity must be positive"), std::string::npos)
      << msg;
}

TEST_F(RobotDescriptionBroken, CameraOnTheWrongLink) {
  const std::string msg =
      refusal(replaced(good_, "<parent link=\"arm_link_5\"/>\n    <child link=\"wrist_camera\"/>",
                       "<parent link=\"arm_link_4\"/>\n    <child link=\"wrist_camera\"/>"));
  EXPECT_NE(msg.find("joint 'wrist_camera_joint': parent is 'arm_link_4', expected 'arm_link_5'"),
            std::string::npos)
      << msg;
}

TEST_F(RobotDescriptionBroken, FootprintBoxMissing) {
  const std::string msg =
      refusal(replaced(good_, "<box size=\"0.580 0.380 0.14\"/>", "<sphere radius=\"0.3\"/>"));
  EXPECT_NE(msg.find("link 'base_link': needs a <collision> with a <box>"), std::string::npos)
      << msg;
}

TEST_F(RobotDescriptionBroken, WheelsDisagree) {
  const std::string msg =
      refusal(replaced(good_, "xyz=\"-0.228 -0.158 -0.034\"", "xyz=\"-0.228 -0.158 -0.044\""));
  EXPECT_NE(msg.find("joint 'wheel_joint_br'"), std::string::npos) << msg;
}

TEST_F(RobotDescriptionBroken, BaseFootprintDisagreesWithWheels) {
  const std::string msg = refusal(replaced(good_, "<origin xyz=\"0 0 0.0815\" rpy=\"0 0 0\"/>",
                                           "<origin xyz=\"0 0 0.09\" rpy=\"0 0 0\"/>"));
  EXPECT_NE(msg.find("joint 'base_footprint_joint'"), std::string::npos) << msg;
}

TEST_F(RobotDescriptionBroken, MissingLaser) {
  std::string xml = cut(good_, "<joint name=\"base_laser_front_joint\"", "</joint>");
  xml = replaced(xml, "<link name=\"base_laser_front_link\"/>", "");
  const std::string msg = refusal(xml);
  EXPECT_NE(msg.find("link 'base_laser_front_link': missing"), std::string::npos) << msg;
}

}  // namespace
}  // namespace orbit::fw
