// orbitd's command-line parsing: "--name value" or "--name=value"; every mistake is named.
#include "orbit/fw/cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string_view>

#ifndef ORBIT_DEFAULT_CONFIG
#error "ORBIT_DEFAULT_CONFIG must be defined by the build (firmware/CMakeLists.txt)"
#endif

namespace orbit::fw {
namespace {

constexpr double kMaxDemoDuration = 3600.0;  // s of simulated time; beyond that it is a typo

bool parse_seconds(std::string_view s, double& out) {
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc{} && res.ptr == s.data() + s.size() && std::isfinite(out);
}

}  // namespace

std::string usage_text() {
  return "usage: orbitd [--config FILE] [--hal sim] (--check-config | --scenario FILE --lockstep "
         "[--log FILE.csv] | --demo [--duration S] [--log FILE.csv])\n"
         "\n"
         "Object-centred orbit/pan teleoperation firmware for the KUKA youBot.\n"
         "\n"
         "  --config FILE    configuration (default: $ORBITD_CONFIG, else " ORBIT_DEFAULT_CONFIG
         ")\n"
         "  --hal sim        hardware layer: sim (the kinematic simulator, lockstep time);\n"
         "                   can (SocketCAN drives) is not built yet\n"
         "  --check-config   load and validate the configuration and robot description, print a\n"
         "                   summary, exit\n"
         "  --scenario FILE  run a scenario (config/scenarios/README.md) against the simulator\n"
         "  --lockstep       simulated time: the run goes as fast as the machine can\n"
         "  --demo           scripted run on the simulator: the arm moves each joint in a smooth\n"
         "                   sine inside its limits, the base drives a gentle curve\n"
         "  --duration S     demo length in simulated seconds (default 10, at most 3600)\n"
         "  --log FILE.csv   write one CSV row per control cycle (scenario or demo)\n"
         "  -h, --help       this text\n"
         "\n"
         "Exit status: 0 success, 1 configuration or run-time error, 2 bad arguments.\n";
}

std::string default_config_path() {
  if (const char* env = std::getenv("ORBITD_CONFIG"); env != nullptr && *env != '\0') {
    return env;
  }
  return ORBIT_DEFAULT_CONFIG;
}

CliParse parse_cli(const std::vector<std::string>& args) {
  CliParse r;
  CliOptions& o = r.options;
  std::set<std::string> seen;
  const std::set<std::string_view> kTakesValue = {"--config", "--hal", "--duration", "--log",
                                                  "--scenario"};
  const std::set<std::string_view> kFlags = {"--help", "-h", "--check-config", "--demo",
                                             "--lockstep"};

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
    } else if (name == "--check-config") {
      o.check_config = true;
    } else if (name == "--demo") {
      o.demo = true;
    } else if (name == "--lockstep") {
      o.lockstep = true;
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
        return {o, "--hal can: the SocketCAN HAL is not built yet; only 'sim' is available"};
      } else {
        return {o, "--hal: unknown HAL '" + value + "' (available: sim)"};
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
  if (static_cast<int>(o.demo) + static_cast<int>(o.check_config) + static_cast<int>(scenario) >
      1) {
    return {o, "--demo, --scenario and --check-config exclude each other"};
  }
  if (!o.demo && seen.count("--duration") != 0) {
    return {o, "--duration applies to --demo only"};
  }
  if (!o.demo && !scenario && seen.count("--log") != 0) {
    return {o, "--log applies to --scenario or --demo only"};
  }
  if (o.lockstep && !scenario) {
    return {o, "--lockstep applies to --scenario only"};
  }
  if (scenario && !o.lockstep) {
    return {o,
            "--scenario needs --lockstep (the real-time loop on the real clock comes with the "
            "firmware issue)"};
  }
  if (!o.demo && !o.check_config && !scenario) {
    return {o, "nothing to run: give --scenario FILE --lockstep, --demo or --check-config"};
  }
  return r;
}

}  // namespace orbit::fw
