// orbitd's command-line parsing: "--name value" or "--name=value"; every mistake is named.
#include "orbit/fw/cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string_view>

#if !defined(ORBIT_DEFAULT_CONFIG) || !defined(ORBIT_DEFAULT_SCENARIO)
#error "ORBIT_DEFAULT_CONFIG and ORBIT_DEFAULT_SCENARIO must be defined by the build"
#endif

namespace orbit::fw {
namespace {

constexpr double kMaxDemoDuration = 3600.0;        // s of simulated time; beyond that it is a typo
constexpr double kMaxTimingRunDuration = 86400.0;  // s: a day, for OSADL-style soak runs

bool parse_seconds(std::string_view s, double& out) {
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc{} && res.ptr == s.data() + s.size() && std::isfinite(out);
}

}  // namespace

std::string usage_text() {
  return "usage: orbitd [--config FILE] [--hal sim|can] MODE\n"
         "  MODE: --check-config\n"
         "      | --calibrate-arm   (with --hal can)\n"
         "      | --scenario FILE --lockstep [--log FILE.csv]\n"
         "      | --scenario FILE [--log FILE.csv] [--no-rt]\n"
         "      | --timing-run S [--report FILE.json] [--scenario FILE] [--log FILE.csv] "
         "[--no-rt]\n"
         "      | --demo [--duration S] [--log FILE.csv]\n"
         "\n"
         "Object-centred orbit/pan teleoperation firmware for the KUKA youBot.\n"
         "\n"
         "  --config FILE     configuration (default: $ORBITD_CONFIG, else " ORBIT_DEFAULT_CONFIG
         ")\n"
         "  --hal sim|can     hardware layer: sim (the kinematic simulator, default) or can (the\n"
         "                    youBot's TMCL drives over SocketCAN, config section can:; the range\n"
         "                    sensors stay simulated, following the drives); can runs on the real\n"
         "                    clock only\n"
         "  --check-config    load and validate the configuration and robot description, print a\n"
         "                    summary, exit; with --hal can also the CAN bus budget, and every\n"
         "                    drive is reached and its watchdog set\n"
         "  --can-fds A[,B]   --hal can over inherited fds carrying struct can_frame (one per\n"
         "                    datagram, e.g. socketpair SOCK_SEQPACKET ends to orbit-drive-emu)\n"
         "                    instead of the configured interfaces: A the arm's bus, B the\n"
         "                    base's (without B, one shared bus). For tests\n"
         "  --input SRC       the operator of a real-clock run: udp:[ADDR:]PORT (the operator\n"
         "                    station, orbit-ocu, over the authenticated link; needs --key),\n"
         "                    joystick:DEVICE (a gamepad on the robot, e.g. /dev/input/js0;\n"
         "                    --mapping FILE, default the Xbox layout of "
         "config/gamepad/xbox.yaml)\n"
         "                    or scenario (the scenario's profiles, the default). With udp or\n"
         "                    joystick the run lasts until SIGINT/SIGTERM, or S with --timing-run\n"
         "  --key FILE        the link's pre-shared key: 64 hex characters, mode 0600\n"
         "                    (orbit-ocu --new-key FILE writes one)\n"
         "  --mapping FILE    gamepad mapping (YAML) for --input joystick:\n"
         "  --scanner SRC     the base laser of a real-clock run: scip:DEVICE (a Hokuyo URG over\n"
         "                    SCIP 2.0, e.g. scip:/dev/ttyACM0) or sim (the simulator's, the\n"
         "                    default)\n"
         "  --wrist SRC       the wrist depth sensor of a real-clock run: depthd:SOCKET (orbitd\n"
         "                    binds SOCKET, orbit-depthd --socket SOCKET sends to it) or sim\n"
         "  --calibrate-arm   youbot_driver's arm calibration (--hal can): every joint drives\n"
         "                    slowly into its end stop until the current threshold, then its\n"
         "                    encoder is zeroed. The arm MOVES INTO ITS HARD STOPS: clear its\n"
         "                    workspace first. Never done automatically\n"
         "  --scenario FILE   run a scenario (config/scenarios/README.md) against the simulator:\n"
         "                    with --lockstep in simulated time, as fast as the machine can;\n"
         "                    without, the real-time loop on the real clock for its duration\n"
         "  --lockstep        simulated time (see --scenario)\n"
         "  --timing-run S    the real-time loop on the real clock for S seconds (at most 86400)\n"
         "                    on a scenario (default " ORBIT_DEFAULT_SCENARIO
         ", its operator\n"
         "                    profiles repeated); prints a cyclictest-like summary\n"
         "  --report FILE     write the timing report as JSON (real-clock runs)\n"
         "  --no-rt           real-clock runs without SCHED_FIFO and locked memory (development\n"
         "                    machines without the privileges; timing means little then)\n"
         "  --demo            scripted run on the simulator: the arm moves each joint in a smooth\n"
         "                    sine inside its limits, the base drives a gentle curve\n"
         "  --duration S      demo length in simulated seconds (default 10, at most 3600)\n"
         "  --log FILE.csv    write one CSV row per control cycle\n"
         "  -h, --help        this text\n"
         "\n"
         "SIGINT or SIGTERM during a real-clock run: the robot brakes to a stop within its\n"
         "acceleration limits, then orbitd exits 0.\n"
         "Exit status: 0 success, 1 configuration or run-time error (including missing real-time\n"
         "privileges, unreachable drives), 2 bad arguments, 3 a real-clock run that ended in\n"
         "FAULT (latched; the log's fault_causes and drive_faults say why).\n";
}

std::string default_scenario_path() {
  return ORBIT_DEFAULT_SCENARIO;
}

std::string default_config_path() {
  if (const char* env = std::getenv("ORBITD_CONFIG"); env != nullptr && *env != '\0') {
    return env;
  }
  return ORBIT_DEFAULT_CONFIG;
}

namespace {

// "A" or "A,B": inherited fds, each >= 3 (0..2 are the standard streams).
bool parse_can_fds(const std::string& text, int& arm, int& base) {
  const auto comma = text.find(',');
  auto one = [](const std::string& t, int& out) {
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    out = std::stoi(t);
    return out >= 3;
  };
  if (comma == std::string::npos) {
    base = -1;
    return one(text, arm);
  }
  return one(text.substr(0, comma), arm) && one(text.substr(comma + 1), base) && arm != base;
}

}  // namespace

CliParse parse_cli(const std::vector<std::string>& args) {
  CliParse r;
  CliOptions& o = r.options;
  std::set<std::string> seen;
  const std::set<std::string_view> kTakesValue = {
      "--config",  "--hal",   "--duration", "--log",     "--scenario", "--timing-run", "--report",
      "--can-fds", "--input", "--key",      "--mapping", "--scanner",  "--wrist"};
  const std::set<std::string_view> kFlags = {"--help",     "-h",      "--check-config", "--demo",
                                             "--lockstep", "--no-rt", "--calibrate-arm"};

  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string name = args[i];
    std::string value;
    bool has_value = false;
    if (const auto eq = name.find('='); name.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    if (kFlags.count(name) != 0) {
      if (has_value) {
        return {o, name + " takes no value"};
      }
    } else if (kTakesValue.count(name) != 0) {
      if (!has_value) {
        if (i + 1 >= args.size()) {
          return {o, name + " needs a value"};
        }
        value = args[++i];
      }
      if (value.empty()) {
        return {o, name + " needs a non-empty value"};
      }
    } else if (name.rfind('-', 0) == 0) {
      return {o, "unknown option '" + name + "' (see --help)"};
    } else {
      return {o, "unexpected argument '" + name + "' (see --help)"};
    }
    if (!seen.insert(name == "-h" ? "--help" : name).second) {
      return {o, name + " given twice"};
    }

    if (name == "--help" || name == "-h") {
      o.help = true;
    } else if (name == "--calibrate-arm") {
      o.calibrate_arm = true;
    } else if (name == "--check-config") {
      o.check_config = true;
    } else if (name == "--demo") {
      o.demo = true;
    } else if (name == "--lockstep") {
      o.lockstep = true;
    } else if (name == "--no-rt") {
      o.no_rt = true;
    } else if (name == "--can-fds") {
      if (!parse_can_fds(value, o.can_arm_fd, o.can_base_fd)) {
        return {
            o, "--can-fds: expected ARM_FD or ARM_FD,BASE_FD (open fds >= 3), got '" + value + "'"};
      }
    } else if (name == "--input") {
      if (value.rfind("udp:", 0) != 0 && value.rfind("joystick:", 0) != 0 && value != "scenario") {
        return {o, "--input: expected udp:[ADDR:]PORT, joystick:DEVICE or scenario, got '" + value +
                       "'"};
      }
      o.input = value == "scenario" ? "" : value;
    } else if (name == "--scanner") {
      if (value.rfind("scip:", 0) != 0 && value != "sim") {
        return {o, "--scanner: expected scip:DEVICE or sim, got '" + value + "'"};
      }
      o.scanner = value == "sim" ? "" : value.substr(5);
      if (value != "sim" && o.scanner.empty()) {
        return {o, "--scanner scip: needs a device path"};
      }
    } else if (name == "--wrist") {
      if (value.rfind("depthd:", 0) != 0 && value != "sim") {
        return {o, "--wrist: expected depthd:SOCKET or sim, got '" + value + "'"};
      }
      o.wrist = value == "sim" ? "" : value.substr(7);
      if (value != "sim" && o.wrist.empty()) {
        return {o, "--wrist depthd: needs a socket path"};
      }
    } else if (name == "--key") {
      o.key = value;
    } else if (name == "--mapping") {
      o.mapping = value;
    } else if (name == "--report") {
      o.report = value;
    } else if (name == "--timing-run") {
      if (!parse_seconds(value, o.timing_run) || !(o.timing_run > 0.0) ||
          o.timing_run > kMaxTimingRunDuration) {
        return {o, "--timing-run: expected seconds in (0, 86400], got '" + value + "'"};
      }
    } else if (name == "--scenario") {
      o.scenario = value;
    } else if (name == "--config") {
      o.config = value;
    } else if (name == "--log") {
      o.log = value;
    } else if (name == "--hal") {
      if (value == "sim") {
        o.hal = HalKind::sim;
      } else if (value == "can") {
        o.hal = HalKind::can;
      } else {
        return {o, "--hal: unknown HAL '" + value + "' (available: sim, can)"};
      }
    } else if (name == "--duration") {
      if (!parse_seconds(value, o.duration) || !(o.duration > 0.0) ||
          o.duration > kMaxDemoDuration) {
        return {o, "--duration: expected seconds in (0, 3600], got '" + value + "'"};
      }
    }
  }
  if (o.help) {
    return r;
  }
  const bool scenario = !o.scenario.empty();
  const bool timing = o.timing_run > 0.0;
  const int modes = static_cast<int>(o.demo) + static_cast<int>(o.check_config) +
                    static_cast<int>(o.calibrate_arm) + static_cast<int>(scenario && !timing) +
                    static_cast<int>(timing);
  if (modes > 1) {
    return {o,
            "--demo, --scenario, --timing-run, --check-config and --calibrate-arm exclude each "
            "other"};
  }
  if (!o.demo && seen.count("--duration") != 0) {
    return {o, "--duration applies to --demo only"};
  }
  if (!o.demo && !scenario && !timing && seen.count("--log") != 0) {
    return {o, "--log applies to --scenario, --timing-run or --demo only"};
  }
  if (o.lockstep && (!scenario || timing)) {
    return {o, "--lockstep applies to --scenario only (a timing run is on the real clock)"};
  }
  const bool real_clock = o.real_clock();
  if (o.no_rt && !real_clock) {
    return {o,
            "--no-rt applies to real-clock runs only (--timing-run, --scenario without "
            "--lockstep)"};
  }
  if (!o.report.empty() && !real_clock) {
    return {o,
            "--report applies to real-clock runs only (--timing-run, --scenario without "
            "--lockstep)"};
  }
  const bool udp = o.input.rfind("udp:", 0) == 0;
  const bool joystick = o.input.rfind("joystick:", 0) == 0;
  if (!o.input.empty() && !o.real_clock()) {
    return {o,
            "--input applies to real-clock runs only (--scenario without --lockstep, "
            "--timing-run)"};
  }
  if ((!o.scanner.empty() || !o.wrist.empty()) && !o.real_clock()) {
    return {o,
            "--scanner and --wrist apply to real-clock runs only (--scenario without --lockstep, "
            "--timing-run)"};
  }
  if (udp && o.key.empty()) {
    return {o, "--input udp: needs --key FILE (the operator link's pre-shared key)"};
  }
  if (!o.key.empty() && !udp) {
    return {o, "--key applies to --input udp: only"};
  }
  if (!o.mapping.empty() && !joystick) {
    return {o, "--mapping applies to --input joystick: only"};
  }
  if (o.can_arm_fd >= 0 && o.hal != HalKind::can) {
    return {o, "--can-fds applies to --hal can only"};
  }
  if (o.calibrate_arm && o.hal != HalKind::can) {
    return {o, "--calibrate-arm needs --hal can (the simulator has nothing to calibrate)"};
  }
  if (o.hal == HalKind::can && (o.demo || o.lockstep)) {
    return {o,
            "--hal can runs on the real clock only: --scenario FILE (without --lockstep), "
            "--timing-run S or --check-config"};
  }
  if (modes == 0) {
    return {o,
            "nothing to run: give --scenario FILE [--lockstep], --timing-run S, --demo, "
            "--check-config or --calibrate-arm"};
  }
  if (timing && !scenario) {
    o.scenario = default_scenario_path();
  }
  return r;
}

}  // namespace orbit::fw
