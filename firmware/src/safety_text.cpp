#include "orbit/fw/safety_text.hpp"

#include <cstdio>

namespace orbit::fw {

std::size_t describe(const control::ActiveSafety& a, char* buf, std::size_t size) noexcept {
  using control::SafetyKind;
  static constexpr const char* kBaseAxis[] = {"vx", "vy", "wz"};
  static constexpr const char* kWheel[] = {"LF", "RF", "LB", "RB"};
  static constexpr const char* kVariable[] = {"qd1", "qd2", "qd3", "qd4", "qd5", "vx", "vy", "wz"};
  const int i = a.index;
  int n = 0;
  switch (a.kind) {
    case SafetyKind::joint_position:
      n = std::snprintf(buf, size, "joint %d limit", i + 1);
      break;
    case SafetyKind::joint_velocity:
      n = std::snprintf(buf, size, "joint %d speed", i + 1);
      break;
    case SafetyKind::base_velocity:
      n = std::snprintf(buf, size, "base %s speed", (i >= 0 && i < 3) ? kBaseAxis[i] : "?");
      break;
    case SafetyKind::acceleration:
      n = std::snprintf(buf, size, "%s acceleration", (i >= 0 && i < 8) ? kVariable[i] : "?");
      break;
    case SafetyKind::wheel_speed:
      n = std::snprintf(buf, size, "wheel %s speed", (i >= 0 && i < 4) ? kWheel[i] : "?");
      break;
    case SafetyKind::wheel_acceleration:
      n = std::snprintf(buf, size, "wheel %s acceleration", (i >= 0 && i < 4) ? kWheel[i] : "?");
      break;
    case SafetyKind::altitude:
      n = std::snprintf(buf, size, "altitude floor %.2f m (point %d)", a.value, i);
      break;
    case SafetyKind::obstacle:
      n = std::snprintf(buf, size, "obstacle %.2f m", a.value);
      break;
    case SafetyKind::object_footprint:
      n = std::snprintf(buf, size, "object at base %.2f m", a.value);
      break;
    case SafetyKind::object_distance:
      n = std::snprintf(buf, size, "object too close %.2f m", a.value);
      break;
  }
  if (n < 0 || size == 0) {
    if (size > 0) {
      buf[0] = '\0';
    }
    return 0;
  }
  return static_cast<std::size_t>(n) < size ? static_cast<std::size_t>(n) : size - 1;
}

const char* to_string(control::qp::Status status) noexcept {
  switch (status) {
    case control::qp::Status::optimal:
      return "optimal";
    case control::qp::Status::infeasible:
      return "infeasible";
    case control::qp::Status::iteration_limit:
      return "iteration_limit";
    case control::qp::Status::invalid_input:
      return "invalid_input";
  }
  return "unknown";
}

}  // namespace orbit::fw
