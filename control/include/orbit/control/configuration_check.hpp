// Validity checks of measured or commanded states against the model, for the real-time path:
// they report what is wrong (and where) instead of letting NaN or out-of-range values flow into
// the kinematics and the QP. The caller decides the reaction (DESIGN section 5).
#pragma once

#include <cstdint>

#include "orbit/control/robot_model.hpp"

namespace orbit::control {

enum class ConfigurationIssue : std::uint8_t {
  kNone = 0,
  kNotFinite,   // NaN or +-Inf
  kBelowLower,  // q < lower - tolerance
  kAboveUpper,  // q > upper + tolerance
};

struct ConfigurationStatus {
  ConfigurationIssue issue = ConfigurationIssue::kNone;
  int joint = -1;  // 0-based index of the first offending joint (arm_joint_{joint+1}); -1 if none

  [[nodiscard]] constexpr bool ok() const noexcept { return issue == ConfigurationIssue::kNone; }
};

// Short English name of the issue, for logs and operator messages (static storage).
const char* to_string(ConfigurationIssue issue) noexcept;

// Checks each arm angle, joint 0 first: not finite, then below lower - tolerance, then above
// upper + tolerance. tolerance (rad, >= 0) allows for encoder noise at a limit. Reports the first
// offending joint only.
ConfigurationStatus check_arm_configuration(const ArmModel& model, const ArmVector& q,
                                            double tolerance = 0.0) noexcept;

// True when x, y and theta are all finite (theta is not range-limited: any angle is a heading).
bool base_pose_valid(const BasePose& pose) noexcept;

// True when the base model can be used by mecanum.hpp: finite, r > 0, lx >= 0, ly >= 0 and
// lx + ly > 0.
bool mecanum_model_valid(const MecanumModel& model) noexcept;

}  // namespace orbit::control
