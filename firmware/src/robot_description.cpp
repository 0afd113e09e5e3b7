// URDF -> control::RobotModel, with the structural checks listed in robot_description.hpp.
#include "orbit/fw/robot_description.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <array>
#include <cmath>
#include <exception>
#include <fstream>
#include <sstream>
#include <utility>

namespace orbit::fw {
namespace {

constexpr double kUnitAxisTolerance = 1e-6;  // |‖axis‖ - 1|; looser than printed digits need
constexpr double kZeroTolerance = 1e-9;      // offsets that must be exactly zero in the URDF
constexpr double kHeightTolerance = 1e-6;    // m, wheels vs. base_footprint_joint agreement

// Builds "source:line: kind 'name': what" messages; the line is found by searching the XML for
// the element's name attribute, because urdfdom does not keep line numbers.
class Reporter {
 public:
  Reporter(std::string source, const std::string& xml) : source_(std::move(source)), xml_(xml) {}

  [[noreturn]] void fail(const std::string& kind, const std::string& name,
                         const std::string& what) const {
    std::ostringstream os;
    os << source_;
    if (const int line = line_of(kind, name); line > 0) {
      os << ':' << line;
    }
    os << ": " << kind << " '" << name << "': " << what;
    throw ConfigError(os.str());
  }

  [[noreturn]] void fail_file(const std::string& what) const {
    throw ConfigError(source_ + ": " + what);
  }

 private:
  // 1-based line of <kind ... name="name" ...>, 0 when not found.
  int line_of(const std::string& kind, const std::string& name) const {
    const std::string needle = "name=\"" + name + "\"";
    for (std::size_t at = xml_.find(needle); at != std::string::npos;
         at = xml_.find(needle, at + 1)) {
      const std::size_t open = xml_.rfind('<', at);
      if (open == std::string::npos || xml_.compare(open + 1, kind.size(), kind) != 0) {
        continue;
      }
      const std::size_t after = open + 1 + kind.size();
      if (after < xml_.size() && xml_[after] != ' ' && xml_[after] != '\t' && xml_[after] != '\n' &&
          xml_[after] != '\r') {
        continue;  // e.g. <link...> vs <linkage...>
      }
      int line = 1;
      for (std::size_t k = 0; k < open; ++k) {
        line += xml_[k] == '\n' ? 1 : 0;
      }
      return line;
    }
    return 0;
  }

  std::string source_;
  const std::string& xml_;
};

bool finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const urdf::Pose& p) {
  const urdf::Rotation& r = p.rotation;
  return finite(p.position) && std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z) &&
         std::isfinite(r.w);
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  T.linear() = quat.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

class Builder {
 public:
  Builder(const urdf::ModelInterface& urdf, const Reporter& report)
      : urdf_(urdf), report_(report) {}

  control::RobotModel build() const {
    control::RobotModel model;
    const urdf::LinkConstSharedPtr base = require_link("base_link");
    model.footprint = footprint(*base);
    model.arm = arm();
    model.base_to_laser = to_isometry(fixed_joint_to("base_laser_front_link", "base_link"));
    model.base_link_height = base_link_height(*base);
    // model.base (MecanumModel) is left zero on purpose: it comes from orbitd.yaml.
    return model;
  }

 private:
  urdf::LinkConstSharedPtr require_link(const std::string& name) const {
    urdf::LinkConstSharedPtr link = urdf_.getLink(name);
    if (!link) {
      report_.fail("link", name, "missing");
    }
    return link;
  }

  urdf::JointConstSharedPtr require_joint(const std::string& name, const std::string& why) const {
    urdf::JointConstSharedPtr joint = urdf_.getJoint(name);
    if (!joint) {
      report_.fail("joint", name, "missing (" + why + ")");
    }
    return joint;
  }

  void require_origin(const urdf::Joint& joint) const {
    if (!finite(joint.parent_to_joint_origin_transform)) {
      report_.fail("joint", joint.name, "origin is not finite");
    }
  }

  void require_parent(const urdf::Joint& joint, const std::string& parent) const {
    if (joint.parent_link_name != parent) {
      report_.fail("joint", joint.name,
                   "parent is '" + joint.parent_link_name + "', expected '" + parent + "'");
    }
  }

  // Origin of the fixed joint that attaches link `child` to link `parent`.
  urdf::Pose fixed_joint_to(const std::string& child, const std::string& parent) const {
    const urdf::LinkConstSharedPtr link = require_link(child);
    const urdf::JointSharedPtr joint = link->parent_joint;
    if (!joint) {
      report_.fail("link", child,
                   "has no parent joint; expected a fixed joint from '" + parent + "'");
    }
    if (joint->type != urdf::Joint::FIXED) {
      report_.fail("joint", joint->name,
                   std::string("is ") + type_name(joint->type) + ", expected fixed (it attaches '" +
                       child + "')");
    }
    require_parent(*joint, parent);
    require_origin(*joint);
    return joint->parent_to_joint_origin_transform;
  }

  control::BaseFootprint footprint(const urdf::Link& base) const {
    for (const urdf::CollisionSharedPtr& collision : base.collision_array) {
      if (!collision || !collision->geometry || collision->geometry->type != urdf::Geometry::BOX) {
        continue;
      }
      const urdf::Pose& origin = collision->origin;
      const urdf::Rotation& r = origin.rotation;
      if (!finite(origin) || std::abs(origin.position.x) > kZeroTolerance ||
          std::abs(origin.position.y) > kZeroTolerance || std::abs(r.x) > kZeroTolerance ||
          std::abs(r.y) > kZeroTolerance || std::abs(r.z) > kZeroTolerance) {
        report_.fail("link", base.name,
                     "the footprint <box> must be centred on base_link in x and y and not rotated");
      }
      const auto& box = static_cast<const urdf::Box&>(*collision->geometry);
      if (!finite(box.dim) || box.dim.x <= 0.0 || box.dim.y <= 0.0) {
        report_.fail("link", base.name, "the footprint <box> needs positive finite x and y sizes");
      }
      return {box.dim.x, box.dim.y};
    }
    report_.fail("link", base.name, "needs a <collision> with a <box> (the base footprint)");
  }

  control::ArmModel arm() const {
    control::ArmModel arm;
    arm.base_to_link0 = to_isometry(fixed_joint_to("arm_link_0", "base_link"));
    for (int i = 0; i < control::kArmJoints; ++i) {
      arm.joints[static_cast<std::size_t>(i)] = arm_joint(i);
    }
    const std::string link5 = "arm_link_" + std::to_string(control::kArmJoints);
    arm.link5_to_palm = to_isometry(fixed_joint_to("gripper_palm_link", link5));
    arm.link5_to_camera = to_isometry(fixed_joint_to("wrist_camera", link5));
    return arm;
  }

  control::ArmJointModel arm_joint(int index) const {
    const std::string name = "arm_joint_" + std::to_string(index + 1);
    const urdf::JointConstSharedPtr joint = require_joint(name, "the arm needs arm_joint_1..5");
    if (joint->type != urdf::Joint::REVOLUTE) {
      report_.fail(
          "joint", name,
          std::string("is ") + type_name(joint->type) + ", expected revolute (with limits)");
    }
    require_parent(*joint, "arm_link_" + std::to_string(index));
    if (const std::string child = "arm_link_" + std::to_string(index + 1);
        joint->child_link_name != child) {
      report_.fail("joint", name,
                   "child is '" + joint->child_link_name + "', expected '" + child + "'");
    }
    require_origin(*joint);

    const urdf::Vector3& a = joint->axis;
    const double norm = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    if (!finite(a) || std::abs(norm - 1.0) > kUnitAxisTolerance) {
      std::ostringstream os;
      os << "axis (" << a.x << ' ' << a.y << ' ' << a.z << ") is not a unit vector";
      report_.fail("joint", name, os.str());
    }

    const urdf::JointLimitsSharedPtr& limits = joint->limits;
    if (!limits) {
      report_.fail("joint", name, "has no <limit>");
    }
    if (!std::isfinite(limits->lower) || !std::isfinite(limits->upper)) {
      report_.fail("joint", name, "limit lower/upper must be finite");
    }
    if (!(limits->lower < limits->upper)) {
      std::ostringstream os;
      os << "limit lower " << limits->lower << " must be < upper " << limits->upper;
      report_.fail("joint", name, os.str());
    }
    if (!std::isfinite(limits->velocity) || limits->velocity <= 0.0) {
      report_.fail("joint", name, "limit velocity must be positive and finite");
    }
    if (!std::isfinite(limits->effort) || limits->effort < 0.0) {
      report_.fail("joint", name, "limit effort must be non-negative and finite");
    }

    control::ArmJointModel model;
    model.origin = to_isometry(joint->parent_to_joint_origin_transform);
    model.axis = Eigen::Vector3d(a.x, a.y, a.z) / norm;
    model.lower = limits->lower;
    model.upper = limits->upper;
    model.max_velocity = limits->velocity;
    model.max_effort = limits->effort;
    return model;
  }

  double base_link_height(const urdf::Link& base) const {
    static constexpr std::array<const char*, control::kWheels> kWheelNames = {"fl", "fr", "bl",
                                                                              "br"};
    double height = 0.0;
    for (std::size_t i = 0; i < kWheelNames.size(); ++i) {
      const std::string name = std::string("wheel_joint_") + kWheelNames[i];
      const urdf::JointConstSharedPtr joint =
          require_joint(name, "base_link_height is derived from the four wheels");
      if (joint->type != urdf::Joint::CONTINUOUS) {
        report_.fail("joint", name,
                     std::string("is ") + type_name(joint->type) + ", expected continuous");
      }
      require_parent(*joint, base.name);
      require_origin(*joint);
      const double radius = wheel_radius(joint->child_link_name);
      const double h = radius - joint->parent_to_joint_origin_transform.position.z;
      if (i == 0) {
        height = h;
      } else if (std::abs(h - height) > kHeightTolerance) {
        std::ostringstream os;
        os << "puts base_link " << h << " m above the floor, wheel_joint_fl " << height << " m";
        report_.fail("joint", name, os.str());
      }
    }
    if (height <= 0.0) {
      report_.fail("link", base.name, "wheels put base_link at or below the floor");
    }

    // If the description has a base_footprint, it must agree with the wheels.
    if (const urdf::JointSharedPtr& joint = base.parent_joint; joint) {
      const urdf::Vector3& p = joint->parent_to_joint_origin_transform.position;
      if (joint->type == urdf::Joint::FIXED && joint->parent_link_name == "base_footprint" &&
          (!finite(p) || std::abs(p.z - height) > kHeightTolerance)) {
        std::ostringstream os;
        os << "z " << p.z << " disagrees with the wheel geometry (radius - wheel z = " << height
           << ")";
        report_.fail("joint", joint->name, os.str());
      }
    }
    return height;
  }

  double wheel_radius(const std::string& link_name) const {
    const urdf::LinkConstSharedPtr link = require_link(link_name);
    for (const urdf::CollisionSharedPtr& collision : link->collision_array) {
      if (!collision || !collision->geometry ||
          collision->geometry->type != urdf::Geometry::CYLINDER) {
        continue;
      }
      const urdf::Vector3& p = collision->origin.position;
      if (!finite(p) || std::abs(p.x) > kZeroTolerance || std::abs(p.y) > kZeroTolerance ||
          std::abs(p.z) > kZeroTolerance) {
        report_.fail("link", link_name, "the wheel <cylinder> must be centred on the wheel axis");
      }
      const double r = static_cast<const urdf::Cylinder&>(*collision->geometry).radius;
      if (!std::isfinite(r) || r <= 0.0) {
        report_.fail("link", link_name, "the wheel <cylinder> radius must be positive");
      }
      return r;
    }
    report_.fail("link", link_name, "needs a <collision> with a <cylinder> (the wheel)");
  }

  const urdf::ModelInterface& urdf_;
  const Reporter& report_;
};

}  // namespace

control::RobotModel parse_robot_model(const std::string& urdf_xml, const std::string& source_name) {
  const Reporter report(source_name, urdf_xml);
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    report.fail_file(std::string("not a valid URDF: ") + e.what());
  }
  if (!urdf) {
    report.fail_file("not a valid URDF (urdfdom refused it; its reason is logged above)");
  }
  return Builder(*urdf, report).build();
}

control::RobotModel load_robot_model(const std::string& urdf_path) {
  std::ifstream in(urdf_path);
  if (!in) {
    throw ConfigError(urdf_path + ": cannot open the robot description");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) {
    throw ConfigError(urdf_path + ": cannot read the robot description");
  }
  return parse_robot_model(text.str(), urdf_path);
}

}  // namespace orbit::fw
