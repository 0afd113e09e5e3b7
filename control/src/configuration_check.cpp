// State validity checks; contract in configuration_check.hpp.
#include "orbit/control/configuration_check.hpp"

#include <cmath>

namespace orbit::control {

const char* to_string(ConfigurationIssue issue) noexcept {
  switch (issue) {
    case ConfigurationIssue::kNone:
      return "ok";
    case ConfigurationIssue::kNotFinite:
      return "not finite";
    case ConfigurationIssue::kBelowLower:
      return "below lower limit";
    case ConfigurationIssue::kAboveUpper:
      return "above upper limit";
  }
  return "unknown";
}

ConfigurationStatus check_arm_configuration(const ArmModel& model, const ArmVector& q,
                                            double tolerance) noexcept {
  for (int i = 0; i < kArmJoints; ++i) {
    const ArmJointModel& joint = model.joints[static_cast<std::size_t>(i)];
    // The comparisons below are false for NaN, so finiteness is tested first and explicitly.
    if (!std::isfinite(q[i])) {
      return {ConfigurationIssue::kNotFinite, i};
    }
    if (q[i] < joint.lower - tolerance) {
      return {ConfigurationIssue::kBelowLower, i};
    }
    if (q[i] > joint.upper + tolerance) {
      return {ConfigurationIssue::kAboveUpper, i};
    }
  }
  return {};
}

bool base_pose_valid(const BasePose& pose) noexcept {
  return std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta);
}

bool mecanum_model_valid(const MecanumModel& model) noexcept {
  return std::isfinite(model.wheel_radius) && std::isfinite(model.lx) && std::isfinite(model.ly) &&
         model.wheel_radius > 0.0 && model.lx >= 0.0 && model.ly >= 0.0 &&
         model.lx + model.ly > 0.0;
}

}  // namespace orbit::control
