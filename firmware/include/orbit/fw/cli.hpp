// orbitd's command line. Parsing is a pure function so the tests can check every error message.
#pragma once

#include <string>
#include <vector>

namespace orbit::fw {

enum class HalKind { sim, can };

struct CliOptions {
  bool help = false;
  std::string config;  // empty: default_config_path()
  HalKind hal = HalKind::sim;
  int can_arm_fd = -1;         // --can-fds: inherited fds instead of the configured CAN interfaces
  int can_base_fd = -1;        // -1 with can_arm_fd >= 0: one shared bus
  bool calibrate_arm = false;  // --calibrate-arm: youbot_driver calibration (--hal can)
  bool check_config = false;   // load and validate config + URDF, print a summary, exit
  bool demo = false;           // scripted simulator run (issue 2)
  double duration = 10.0;      // s, demo length (simulated time)
  std::string log;             // scenario or demo CSV; empty: no log
  std::string scenario;        // scenario file; empty: none
  bool lockstep = false;       // simulated time; without it a scenario runs on the real clock
  double timing_run = 0.0;     // s, > 0: a timing run of this length on the real clock
  std::string report;          // timing report JSON; empty: none
  bool no_rt = false;          // real-clock runs without SCHED_FIFO / mlockall
  std::string input;           // --input udp:... or joystick:...; empty: the scenario's profiles
  std::string key;             // --key FILE (udp)
  std::string mapping;         // --mapping FILE (joystick); empty: the default Xbox layout
  std::string scanner;         // --scanner scip:DEVICE: the Hokuyo over SCIP 2.0; empty: simulated
  std::string wrist;           // --wrist depthd:SOCKET: orbit-depthd's datagrams; empty: simulated
  bool real_clock() const noexcept { return timing_run > 0.0 || (!scenario.empty() && !lockstep); }
};

// Outcome of parsing: either options or a message for stderr (usage errors exit with 2).
struct CliParse {
  CliOptions options;
  std::string error;  // empty when parsing succeeded
};

// args excludes argv[0].
CliParse parse_cli(const std::vector<std::string>& args);

// The --help text.
std::string usage_text();

// The configuration used without --config: $ORBITD_CONFIG if set and non-empty, else the
// compile-time ORBIT_DEFAULT_CONFIG (CMake cache variable; the source tree's config/orbitd.yaml
// unless a packaged build points it elsewhere, e.g. /etc/orbit/orbitd.yaml).
std::string default_config_path();

// The scenario of a --timing-run without --scenario: the compile-time ORBIT_DEFAULT_SCENARIO
// (the source tree's config/scenarios/paper_case1.yaml, or the packaged copy).
std::string default_scenario_path();

}  // namespace orbit::fw
