#include "orbit/fw/range_sensor_setup.hpp"

#include <exception>

#include "orbit/fw/config_error.hpp"

namespace orbit::fw {

std::string depth_receiver_summary(const hal::DepthSocketReceiver& receiver) {
  const hal::DepthReceiverCounters& c = receiver.counters();
  std::string s = "wrist depth      " + receiver.path() + ": " + std::to_string(c.datagrams) +
                  " datagrams, " + std::to_string(c.accepted) + " accepted, " +
                  std::to_string(c.rejected()) + " rejected";
  for (int i = 0; i < hal::kDepthDecodeErrorCount; ++i) {
    const std::uint64_t n = c.decode_rejects[static_cast<std::size_t>(i)];
    if (n != 0) {
      s += " (" + std::string(hal::to_string(static_cast<hal::DepthDecodeError>(i))) + " " +
           std::to_string(n) + ")";
    }
  }
  s += ", old sequence " + std::to_string(c.old_sequence) + ", foreign uid " +
       std::to_string(c.foreign_uid) + ", depthd restarts " + std::to_string(c.session_changes);
  return s;
}

std::string RealRangeSensors::summary() const {
  std::string s;
  if (scanner) {
    s += "base scanner     " + scanner->summary() + "\n";
  }
  if (wrist) {
    s += depth_receiver_summary(*wrist) + "\n";
  }
  return s;
}

RealRangeSensors make_range_sensors(const CliOptions& opt, const OrbitdConfig& cfg) {
  RealRangeSensors sensors;
  if (!opt.wrist.empty()) {
    try {
      sensors.wrist = std::make_unique<hal::DepthSocketReceiver>(opt.wrist);
    } catch (const std::exception& e) {
      throw ConfigError("--wrist depthd:" + opt.wrist + ": " + e.what());
    }
  }
  if (!opt.scanner.empty()) {
    ScannerThreadConfig sc;
    sc.device_path = opt.scanner;
    // A scanner is stale for the supervisor after timeouts.range_sensor_stale; the driver
    // restarts a stalled stream well before that, so a transient stall never stops the robot.
    sc.device.stall_timeout_ns =
        static_cast<std::int64_t>(0.5 * cfg.timeouts.range_sensor_stale * 1e9);
    sensors.scanner = std::make_unique<ScannerThread>(sc);
  }
  return sensors;
}

}  // namespace orbit::fw
