// The command line of orbit-drive-emu, parsed into an EmulatorConfig, the fault list and the
// program's own options. Parsing is a pure function (no I/O), so every mistake is testable; the
// program prints the message and exits 2.
//
// orbit-drive-emu  (--arm IFACE | --arm-fd N)? (--base IFACE | --base-fd N)? | (--bus IFACE |
// --bus-fd N)
//   [--q q1,q2,q3,q4,q5] [--uncalibrated] [--duration S] [--seed K] [--stats]
//   [--no-reply N[@T]] [--late N:US[@T]] [--flags N:BITS[@T]] [--hold-flags N:BITS[@T]]
//   [--garbage N:PROB[@T]] [--bus-off arm|base|bus[@T]] [--restart-after S]   (fault options
//   repeat)
//   [--scenario FILE] [--config FILE] [--scip-link PATH] [--depth-socket PATH]
//   [--scip-checksum-every N] [--scip-truncate-every N] [--scip-stall-at S --scip-stall-for S]
//   [--scip-unplug-at S [--scip-replug-after S]] [--depth-stop-at S]
// The emulated sensors (--scip-link, --depth-socket) need --scenario (the scene and the base's
// initial world pose); the robot model comes from --config (the program's default: orbitd's).
// N: module id 1..10 (emulated on the given buses); T: seconds after start, >= 0; US: microseconds
// > 0; BITS: AP 156 bits, decimal or 0x hex, non-zero; PROB in [0, 1]; S > 0. `--opt=value` also
// works.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "orbit/sim/tmcl_emulator.hpp"
#include "orbit/sim/tmcl_emulator_faults.hpp"

namespace orbit::sim {

struct EmulatorPortSpec {
  std::string interface;  // CAN interface name, or empty
  int fd = -1;            // inherited fd, or -1
  bool used() const noexcept { return !interface.empty() || fd >= 0; }
};

// The emulated range sensors (sim_stub/emu/emulated_sensors.hpp). Times: s after start, < 0 off.
struct EmulatedSensorOptions {
  std::string scenario_path;  // empty: no scene (then no sensor may be asked for)
  std::string config_path;    // empty: the program's default
  std::string scip_link;      // SCIP 2.0 pty symlink; empty: no laser
  std::string depth_socket;   // orbit-depthd datagram socket path; empty: no wrist depth
  unsigned scip_checksum_every = 0;
  unsigned scip_truncate_every = 0;
  double scip_stall_at = -1.0;
  double scip_stall_for = 0.0;
  double scip_unplug_at = -1.0;
  double scip_replug_after = -1.0;  // < 0: stays unplugged
  double depth_stop_at = -1.0;
  bool any() const noexcept { return !scip_link.empty() || !depth_socket.empty(); }
};

struct EmulatorOptions {
  EmulatorConfig config;  // module ports set from the interfaces given
  std::vector<EmulatorFault> faults;
  std::array<EmulatorPortSpec, kEmulatorPortCount> ports{};  // 0 = arm or the single bus, 1 = base
  bool single_bus = false;
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
  bool stats = false;
  bool help = false;  // -h / --help: print usage, exit 0
  EmulatedSensorOptions sensors;
};

struct EmulatorCliResult {
  bool ok = false;
  std::string error;  // when !ok: what is wrong, naming the option
  EmulatorOptions options;
};

// argv[0] is the program name.
EmulatorCliResult parse_emulator_args(int argc, const char* const* argv);
// argv as strings (tests).
EmulatorCliResult parse_emulator_args(const std::vector<std::string>& args);

const char* emulator_usage() noexcept;

}  // namespace orbit::sim
