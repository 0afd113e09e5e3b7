#include "status_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "orbit/control/whole_body_controller.hpp"
#include "orbit/fw/safety_text.hpp"
#include "orbit/fw/supervisor.hpp"
#include "orbit/hal/status.hpp"

namespace orbit::tools::ocu {

namespace {

struct BitName {
  std::uint32_t bit;
  const char* name;
};

template <std::size_t N>
std::string bit_words(std::uint32_t bits, const std::array<BitName, N>& names) {
  std::string out;
  std::uint32_t known = 0;
  for (const BitName& b : names) {
    known |= b.bit;
    if ((bits & b.bit) != 0) {
      out += out.empty() ? "" : ", ";
      out += b.name;
    }
  }
  if ((bits & ~known) != 0) {
    char hex[32];
    std::snprintf(hex, sizeof hex, "unknown bits 0x%x", bits & ~known);
    out += out.empty() ? "" : ", ";
    out += hex;
  }
  return out;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

const char* mode_words(std::uint8_t mode) {
  switch (mode) {
    case 0:
      return "none";
    case static_cast<std::uint8_t>(fw::link::IntentMode::orbit):
      return "orbit";
    case static_cast<std::uint8_t>(fw::link::IntentMode::pan):
      return "pan";
  }
  return "unknown";
}

std::string metres(float v) {
  return std::isfinite(v) ? fmt("%.3f m", v) : std::string("none");
}

}  // namespace

std::string state_words(std::uint8_t state) {
  using fw::SupervisorState;
  switch (static_cast<SupervisorState>(state)) {
    case SupervisorState::boot:
      return "BOOT";
    case SupervisorState::idle:
      return "IDLE";
    case SupervisorState::teleop_orbit:
      return "TELEOP orbit";
    case SupervisorState::teleop_pan:
      return "TELEOP pan";
    case SupervisorState::stopping:
      return "STOPPING";
    case SupervisorState::fault:
      return "FAULT";
  }
  return "unknown state " + std::to_string(state);
}

std::string stop_reason_words(std::uint32_t bits) {
  static constexpr std::array<BitName, 6> kNames{{
      {fw::kStopOperator, "operator (deadman released or commands too old)"},
      {fw::kStopRange, "range sensor without a usable reading"},
      {fw::kStopObjectLost, "object lost: no confident depth estimate"},
      {fw::kStopController, "QP gave no usable command"},
      {fw::kStopRequested, "orbitd is shutting down"},
      {fw::kStopFault, "fault"},
  }};
  return bit_words(bits, kNames);
}

std::string fault_cause_words(std::uint32_t bits) {
  static constexpr std::array<BitName, 4> kNames{{
      {fw::kCauseDrive, "drive fault"},
      {fw::kCauseFeedbackLost, "drive feedback lost"},
      {fw::kCauseOverruns, "control loop overruns"},
      {fw::kCauseConfiguration, "joint or base pose unusable"},
  }};
  return bit_words(bits, kNames);
}

std::string drive_fault_words(std::uint32_t bits) {
  static constexpr std::array<BitName, 10> kNames{{
      {hal::kFaultOverCurrent, "over-current"},
      {hal::kFaultUnderVoltage, "under-voltage"},
      {hal::kFaultOverVoltage, "over-voltage"},
      {hal::kFaultOverTemperature, "over-temperature"},
      {hal::kFaultHall, "hall sensor"},
      {hal::kFaultEncoder, "encoder"},
      {hal::kFaultCommTimeout, "drive communication timeout"},
      {hal::kFaultI2t, "I2t (motor overload)"},
      {hal::kFaultEmergencyStop, "emergency stop"},
      {hal::kFaultBus, "CAN bus off"},
  }};
  return bit_words(bits, kNames);
}

std::string safety_words(const fw::link::StatusSafety& s) {
  if (s.kind > static_cast<std::uint8_t>(control::SafetyKind::object_distance)) {
    return "unknown limit kind " + std::to_string(s.kind);
  }
  control::ActiveSafety a;
  a.kind = static_cast<control::SafetyKind>(s.kind);
  a.index = s.index;
  a.value = s.value;
  char buf[96];
  fw::describe(a, buf, sizeof buf);
  return buf;
}

std::string render_status(const StatusViewInput& in) {
  std::ostringstream o;
  o << "orbit-ocu  -> " << in.target << "   " << in.source << "   t " << fmt("%.1f s", in.t_s)
    << "\n";
  if (in.last_sent != nullptr) {
    const fw::link::CommandPacket& c = *in.last_sent;
    o << "sent       seq " << c.sequence << "  "
      << (c.intent.deadman ? "deadman HELD" : "deadman released") << "  "
      << mode_words(static_cast<std::uint8_t>(c.intent.mode)) << "  axes";
    for (float a : c.intent.axes) {
      o << fmt(" %+.2f", a);
    }
    if (c.intent.turbo) {
      o << "  turbo";
    }
    if (c.intent.recentre) {
      o << "  recentre";
    }
    if (c.intent.reset) {
      o << "  reset";
    }
    if (c.intent.stop) {
      o << "  STOP";
    }
    if (in.sending_stopped) {
      o << "  (script ended: no longer sending)";
    }
    o << "\n";
  } else {
    o << "sent       nothing yet\n";
  }
  const LinkQuality& q = in.quality;
  o << "link       status rx " << q.status_received << "  lost " << q.status_lost << "  rejected "
    << q.status_rejected << "  stale " << q.status_stale << "  rtt "
    << (q.rtt_ms ? fmt("%.1f ms", *q.rtt_ms) : std::string("-")) << " (mean "
    << (q.rtt_samples > 0 ? fmt("%.1f ms", q.rtt_mean_ms) : std::string("-")) << ")";
  if (q.send_errors > 0) {
    o << "  send errors " << q.send_errors;
  }
  o << "\n";
  if (in.status == nullptr) {
    o << "state      no status from orbitd yet\n";
    return o.str();
  }
  const fw::link::StatusPacket& s = *in.status;
  o << "state      " << state_words(s.state);
  if (s.state == static_cast<std::uint8_t>(fw::SupervisorState::fault)) {
    const std::string causes = fault_cause_words(s.fault_causes);
    o << ": " << (causes.empty() ? "cause not reported" : causes);
  }
  o << "   (status " << fmt("%.2f s", in.status_age_s) << " old)\n";
  if (s.stop_reasons != 0) {
    o << "stopped by " << stop_reason_words(s.stop_reasons) << "\n";
  }
  if (s.drive_faults != 0) {
    o << "drives     " << drive_fault_words(s.drive_faults) << "\n";
  }
  o << "mode       " << mode_words(s.mode) << "\n";
  o << "distance   r " << metres(s.r) << "   r_d " << metres(s.r_d) << "\n";
  o << "view error "
    << fmt("%.1f deg", static_cast<double>(s.view_error) * 180.0 / std::numbers::pi) << "\n";
  o << "camera     altitude " << metres(s.camera_altitude) << "   nearest obstacle "
    << metres(s.nearest_obstacle) << "\n";
  o << "limits     ";
  const int n = std::min<int>(s.safety_count, fw::link::kMaxStatusSafety);
  if (n == 0) {
    o << "none active";
  }
  for (int i = 0; i < n; ++i) {
    o << (i > 0 ? ", " : "") << safety_words(s.safety[static_cast<std::size_t>(i)]);
  }
  o << "\n";
  o << "QP         "
    << (s.qp_status <= static_cast<std::uint8_t>(control::qp::Status::invalid_input)
            ? fw::to_string(static_cast<control::qp::Status>(s.qp_status))
            : "unknown")
    << (s.qp_fallback ? "  (fallback: braking)" : "") << "\n";
  o << "robot link commands accepted " << s.commands_accepted << "  rejected "
    << s.commands_rejected << "  lost " << s.commands_lost << "  age "
    << fmt("%.1f ms", s.command_age_ms) << "\n";
  return o.str();
}

std::string ansi_frame(const std::string& text) {
  std::string out = "\x1b[H";
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    out.append(text, start, end - start);
    out += "\x1b[K\n";
    start = end + 1;
  }
  out += "\x1b[J";
  return out;
}

}  // namespace orbit::tools::ocu
