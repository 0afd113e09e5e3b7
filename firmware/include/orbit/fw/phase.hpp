// The six phases of one control cycle (DESIGN §1), named for telemetry and timing reports.
#pragma once

#include <cstdint>

namespace orbit::fw {

enum class Phase : std::uint8_t { sample, estimate, control, supervise, actuate, record };
inline constexpr int kPhaseCount = 6;

constexpr const char* to_string(Phase p) noexcept {
  switch (p) {
    case Phase::sample:
      return "sample";
    case Phase::estimate:
      return "estimate";
    case Phase::control:
      return "control";
    case Phase::supervise:
      return "supervise";
    case Phase::actuate:
      return "actuate";
    case Phase::record:
      return "record";
  }
  return "?";
}

}  // namespace orbit::fw
