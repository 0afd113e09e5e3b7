// The real range sensors of a real-clock run (--scanner scip:DEVICE, --wrist depthd:SOCKET): built
// at init, before the RT thread starts, and reported on at the end. Each one left unset keeps the
// simulator's sensor.
#pragma once

#include <memory>
#include <string>

#include "orbit/fw/cli.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/scanner_thread.hpp"
#include "orbit/hal/depth/depth_socket.hpp"

namespace orbit::fw {

struct RealRangeSensors {
  std::unique_ptr<ScannerThread> scanner;           // its own thread: the SCIP driver
  std::unique_ptr<hal::DepthSocketReceiver> wrist;  // read by the RT thread, never blocks
  // One line per sensor for orbitd's end-of-run report; empty without real sensors.
  std::string summary() const;
};

// Throws ConfigError when a sensor cannot be set up (the depth socket path is taken, …). A
// scanner that is not plugged in is no error here: its thread keeps trying, and the cycle sees a
// stale scanner (DESIGN §5) until it streams.
RealRangeSensors make_range_sensors(const CliOptions& opt, const OrbitdConfig& cfg);

// The receiver's counters in one line.
std::string depth_receiver_summary(const hal::DepthSocketReceiver& receiver);

}  // namespace orbit::fw
