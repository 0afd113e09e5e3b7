#include "orbit/sim/tmcl_emulator_cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>

#include "orbit/hal/can/youbot_bus_layout.hpp"
#include "orbit/hal/can/youbot_units.hpp"

namespace orbit::sim {

namespace youbot = hal::youbot;

namespace {

constexpr double kMaxSeconds = 1e6;
constexpr std::int64_t kMaxLateUs = 10'000'000;  // 10 s

struct CliError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The message from its parts, appended in place.
template <typename... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  std::string what;
  (what.append(parts), ...);
  throw CliError(what);
}

std::optional<double> to_double(const std::string& s) {
  if (s.empty()) {
    return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> to_int(const std::string& s, int base = 10) {
  if (s.empty() || s[0] == ' ' || s[0] == '+') {
    return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, base);
  if (errno != 0 || end != s.c_str() + s.size()) {
    return std::nullopt;
  }
  return static_cast<std::int64_t>(v);
}

std::optional<std::uint64_t> to_uint(const std::string& s, int base = 10) {
  if (s.empty() || s[0] == '-' || s[0] == '+' || s[0] == ' ') {
    return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, base);
  if (errno != 0 || end != s.c_str() + s.size()) {
    return std::nullopt;
  }
  return static_cast<std::uint64_t>(v);
}

double positive_seconds(const std::string& opt, const std::string& s) {
  const auto v = to_double(s);
  if (!v || !(*v > 0.0) || *v > kMaxSeconds) {
    fail(opt, ": '", s, "' is not a time in seconds in (0, 1e6]");
  }
  return *v;
}

// "BODY[@T]": splits off the start time (seconds >= 0) in ns.
std::string split_time(const std::string& opt, const std::string& arg, std::int64_t& at_ns) {
  at_ns = 0;
  const auto at = arg.find('@');
  if (at == std::string::npos) {
    return arg;
  }
  const std::string t = arg.substr(at + 1);
  const auto v = to_double(t);
  if (!v || *v < 0.0 || *v > kMaxSeconds) {
    fail(opt, ": start time '@", t, "' is not seconds in [0, 1e6]");
  }
  at_ns = std::llround(*v * 1e9);
  return arg.substr(0, at);
}

std::uint8_t module_id(const std::string& opt, const std::string& s) {
  const auto v = to_int(s);
  if (!v || !youbot::is_module_id(static_cast<int>(std::clamp<std::int64_t>(*v, -1, 1000)))) {
    fail(opt, ": module '", s, "' is not a module id 1..10");
  }
  return static_cast<std::uint8_t>(*v);
}

// "N:REST" -> N, REST.
std::uint8_t module_and_rest(const std::string& opt, const std::string& body, std::string& rest,
                             const char* what) {
  const auto colon = body.find(':');
  if (colon == std::string::npos) {
    fail(opt, ": expected N:", what, ", got '", body, "'");
  }
  rest = body.substr(colon + 1);
  return module_id(opt, body.substr(0, colon));
}

int fd_number(const std::string& opt, const std::string& s) {
  const auto v = to_int(s);
  if (!v || *v < 0 || *v > std::numeric_limits<int>::max()) {
    fail(opt, ": '", s, "' is not a file descriptor number");
  }
  return static_cast<int>(*v);
}

std::array<double, hal::kArmJointCount> joint_angles(const std::string& s) {
  std::vector<std::string> parts;
  std::string cur;
  for (const char ch : s) {
    if (ch == ',') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  parts.push_back(cur);
  if (parts.size() != hal::kArmJointCount) {
    fail("--q: expected 5 comma-separated angles (rad), got ", std::to_string(parts.size()));
  }
  std::array<double, hal::kArmJointCount> q{};
  for (int j = 0; j < hal::kArmJointCount; ++j) {
    const auto v = to_double(parts[j]);
    if (!v) {
      fail("--q: joint ", std::to_string(j + 1), ": '", parts[j], "' is not a number");
    }
    const auto& units = youbot::kArmDriveUnits[j];
    const std::int32_t ticks = youbot::angle_to_ticks(units, *v);
    const std::int32_t lower = kArmLowerTickLimits[j] - kStopMarginTicks;
    if (ticks > 0 || ticks < lower) {
      const double a = youbot::ticks_to_angle(units, 0);
      const double b = youbot::ticks_to_angle(units, lower);
      fail("--q: joint ", std::to_string(j + 1), ": ", parts[j], " rad is beyond its end stops [",
           std::to_string(std::min(a, b)), ", ", std::to_string(std::max(a, b)), "] rad");
    }
    q[j] = *v;
  }
  return q;
}

struct PendingFault {
  std::string opt;
  EmulatorFault fault;
  std::string bus_name;  // bus_off
};

EmulatorCliResult parse(const std::vector<std::string>& args) {
  EmulatorCliResult result;
  EmulatorOptions& o = result.options;
  std::vector<PendingFault> faults;
  std::string arm_iface, base_iface, bus_iface;
  int arm_fd = -1, base_fd = -1, bus_fd = -1;
  bool have_q = false, have_duration = false, have_seed = false, have_restart = false;
  double restart_after_s = -1.0;

  auto set_once = [](bool& flag, const std::string& opt) {
    if (flag) {
      fail(opt, " given twice");
    }
    flag = true;
  };
  std::array<bool, 6> port_given{};  // arm, base, bus, arm-fd, base-fd, bus-fd
  EmulatedSensorOptions& so = o.sensors;
  std::array<bool, 12> sensor_given{};
  auto path_value = [&](const std::string& opt, const std::string& v, std::size_t slot) {
    set_once(sensor_given[slot], opt);
    if (v.empty()) {
      fail(opt, ": empty path");
    }
    return v;
  };
  auto count_value = [&](const std::string& opt, const std::string& v, std::size_t slot) {
    set_once(sensor_given[slot], opt);
    const auto n = to_uint(v);
    if (!n || *n == 0 || *n > 1'000'000) {
      fail(opt, ": '", v, "' is not a count in [1, 1000000]");
    }
    return static_cast<unsigned>(*n);
  };
  auto start_value = [&](const std::string& opt, const std::string& v, std::size_t slot) {
    set_once(sensor_given[slot], opt);
    const auto t = to_double(v);
    if (!t || *t < 0.0 || *t > kMaxSeconds) {
      fail(opt, ": '", v, "' is not seconds in [0, 1e6]");
    }
    return *t;
  };

  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string opt = args[i];
    std::optional<std::string> inline_value;
    if (opt.rfind("--", 0) == 0) {
      const auto eq = opt.find('=');
      if (eq != std::string::npos) {
        inline_value = opt.substr(eq + 1);
        opt = opt.substr(0, eq);
      }
    }
    auto value = [&]() -> std::string {
      if (inline_value) {
        return *inline_value;
      }
      if (i + 1 >= args.size()) {
        fail(opt, " needs a value");
      }
      return args[++i];
    };
    auto no_value = [&]() {
      if (inline_value) {
        fail(opt, " takes no value");
      }
    };

    if (opt == "-h" || opt == "--help") {
      no_value();
      o.help = true;
    } else if (opt == "--arm") {
      set_once(port_given[0], opt);
      arm_iface = value();
      if (arm_iface.empty()) {
        fail("--arm: empty interface name");
      }
    } else if (opt == "--base") {
      set_once(port_given[1], opt);
      base_iface = value();
      if (base_iface.empty()) {
        fail("--base: empty interface name");
      }
    } else if (opt == "--bus") {
      set_once(port_given[2], opt);
      bus_iface = value();
      if (bus_iface.empty()) {
        fail("--bus: empty interface name");
      }
    } else if (opt == "--arm-fd") {
      set_once(port_given[3], opt);
      arm_fd = fd_number(opt, value());
    } else if (opt == "--base-fd") {
      set_once(port_given[4], opt);
      base_fd = fd_number(opt, value());
    } else if (opt == "--bus-fd") {
      set_once(port_given[5], opt);
      bus_fd = fd_number(opt, value());
    } else if (opt == "--q") {
      set_once(have_q, opt);
      o.config.q = joint_angles(value());
    } else if (opt == "--uncalibrated") {
      no_value();
      o.config.calibrated = false;
    } else if (opt == "--duration") {
      set_once(have_duration, opt);
      o.duration_s = positive_seconds(opt, value());
    } else if (opt == "--seed") {
      set_once(have_seed, opt);
      const std::string s = value();
      const auto v = to_uint(s);
      if (!v) {
        fail("--seed: '", s, "' is not a non-negative integer");
      }
      o.config.seed = *v;
    } else if (opt == "--stats") {
      no_value();
      o.stats = true;
    } else if (opt == "--restart-after") {
      set_once(have_restart, opt);
      restart_after_s = positive_seconds(opt, value());
    } else if (opt == "--no-reply") {
      PendingFault f{opt, {}, {}};
      f.fault.kind = EmulatorFaultKind::no_reply;
      f.fault.module = module_id(opt, split_time(opt, value(), f.fault.at_ns));
      faults.push_back(f);
    } else if (opt == "--late") {
      PendingFault f{opt, {}, {}};
      f.fault.kind = EmulatorFaultKind::late_reply;
      std::string us;
      f.fault.module = module_and_rest(opt, split_time(opt, value(), f.fault.at_ns), us, "US");
      const auto v = to_int(us);
      if (!v || *v <= 0 || *v > kMaxLateUs) {
        fail(opt, ": delay '", us, "' is not microseconds in [1, 10000000]");
      }
      f.fault.delay_ns = *v * 1000;
      faults.push_back(f);
    } else if (opt == "--flags" || opt == "--hold-flags") {
      PendingFault f{opt, {}, {}};
      f.fault.kind = EmulatorFaultKind::flags;
      f.fault.hold = opt == "--hold-flags";
      std::string bits;
      f.fault.module = module_and_rest(opt, split_time(opt, value(), f.fault.at_ns), bits, "BITS");
      const auto v = to_uint(bits, 0);
      if (!v || *v == 0 || *v > std::numeric_limits<std::uint32_t>::max()) {
        fail(opt, ": bits '", bits, "' are not a non-zero 32-bit number (decimal or 0x hex)");
      }
      f.fault.bits = static_cast<std::uint32_t>(*v);
      faults.push_back(f);
    } else if (opt == "--garbage") {
      PendingFault f{opt, {}, {}};
      f.fault.kind = EmulatorFaultKind::garbage;
      std::string prob;
      f.fault.module = module_and_rest(opt, split_time(opt, value(), f.fault.at_ns), prob, "PROB");
      const auto v = to_double(prob);
      if (!v || *v < 0.0 || *v > 1.0) {
        fail(opt, ": probability '", prob, "' is not in [0, 1]");
      }
      f.fault.probability = *v;
      faults.push_back(f);
    } else if (opt == "--bus-off") {
      PendingFault f{opt, {}, {}};
      f.fault.kind = EmulatorFaultKind::bus_off;
      f.bus_name = split_time(opt, value(), f.fault.at_ns);
      if (f.bus_name != "arm" && f.bus_name != "base" && f.bus_name != "bus") {
        fail(opt, ": '", f.bus_name, "' is not arm, base or bus");
      }
      faults.push_back(f);
    } else if (opt == "--scenario") {
      so.scenario_path = path_value(opt, value(), 0);
    } else if (opt == "--config") {
      so.config_path = path_value(opt, value(), 1);
    } else if (opt == "--scip-link") {
      so.scip_link = path_value(opt, value(), 2);
    } else if (opt == "--depth-socket") {
      so.depth_socket = path_value(opt, value(), 3);
    } else if (opt == "--scip-checksum-every") {
      so.scip_checksum_every = count_value(opt, value(), 4);
    } else if (opt == "--scip-truncate-every") {
      so.scip_truncate_every = count_value(opt, value(), 5);
    } else if (opt == "--scip-stall-at") {
      so.scip_stall_at = start_value(opt, value(), 6);
    } else if (opt == "--scip-stall-for") {
      set_once(sensor_given[7], opt);
      so.scip_stall_for = positive_seconds(opt, value());
    } else if (opt == "--scip-unplug-at") {
      so.scip_unplug_at = start_value(opt, value(), 8);
    } else if (opt == "--scip-replug-after") {
      set_once(sensor_given[9], opt);
      so.scip_replug_after = positive_seconds(opt, value());
    } else if (opt == "--depth-stop-at") {
      so.depth_stop_at = start_value(opt, value(), 10);
    } else if (opt.rfind('-', 0) == 0) {
      fail("unknown option ", opt);
    } else {
      fail("unexpected argument '", opt, "'");
    }
  }
  if (o.help) {
    result.ok = true;
    return result;
  }

  // Emulated sensors.
  if (so.any() && so.scenario_path.empty()) {
    fail(so.scip_link.empty() ? "--depth-socket" : "--scip-link",
         " needs --scenario (the scene and the base's start pose)");
  }
  const bool scip_fault = sensor_given[4] || sensor_given[5] || sensor_given[6] ||
                          sensor_given[7] || sensor_given[8] || sensor_given[9];
  if (scip_fault && so.scip_link.empty()) {
    fail("the --scip-* fault options need --scip-link");
  }
  if (sensor_given[6] != sensor_given[7]) {
    fail("--scip-stall-at and --scip-stall-for go together");
  }
  if (sensor_given[9] && !sensor_given[8]) {
    fail("--scip-replug-after needs --scip-unplug-at");
  }
  if (sensor_given[10] && so.depth_socket.empty()) {
    fail("--depth-stop-at needs --depth-socket");
  }
  if (!so.scip_link.empty() && so.scip_link == so.depth_socket) {
    fail("--scip-link and --depth-socket are the same path");
  }

  // Buses.
  const bool single = !bus_iface.empty() || bus_fd >= 0;
  if (!bus_iface.empty() && bus_fd >= 0) {
    fail("--bus and --bus-fd both given: choose one");
  }
  if (!arm_iface.empty() && arm_fd >= 0) {
    fail("--arm and --arm-fd both given: choose one");
  }
  if (!base_iface.empty() && base_fd >= 0) {
    fail("--base and --base-fd both given: choose one");
  }
  const bool arm = !arm_iface.empty() || arm_fd >= 0;
  const bool base = !base_iface.empty() || base_fd >= 0;
  if (single && (arm || base)) {
    fail("--bus/--bus-fd put every module on one bus: do not combine with --arm/--base");
  }
  if (!single && !arm && !base) {
    fail("no bus given: use --arm and/or --base, or --bus (or their -fd forms)");
  }
  if (arm_fd >= 0 && arm_fd == base_fd) {
    fail("--arm-fd and --base-fd are the same fd");
  }
  o.single_bus = single;
  if (single) {
    o.ports[0] = {bus_iface, bus_fd};
    const auto q = o.config.q;
    const auto calibrated = o.config.calibrated;
    const auto seed = o.config.seed;
    o.config = EmulatorConfig::one_bus();
    o.config.q = q;
    o.config.calibrated = calibrated;
    o.config.seed = seed;
  } else {
    o.ports[0] = {arm_iface, arm_fd};
    o.ports[1] = {base_iface, base_fd};
    for (int id = youbot::kMinModuleId; id <= youbot::kMaxModuleId; ++id) {
      const bool wheel = youbot::is_wheel_module(id);
      o.config.module_port[id] = wheel ? (base ? 1 : kNoPort) : (arm ? 0 : kNoPort);
    }
  }

  // Faults, now that we know which modules exist.
  bool any_bus_off = false;
  for (PendingFault& f : faults) {
    if (f.fault.kind == EmulatorFaultKind::bus_off) {
      any_bus_off = true;
      if (single) {
        if (f.bus_name != "bus") {
          fail(f.opt, ": with one bus (--bus) the name is 'bus'");
        }
        f.fault.port = 0;
      } else if (f.bus_name == "bus") {
        fail(f.opt, ": 'bus' needs --bus; name arm or base");
      } else if (f.bus_name == "arm") {
        if (!arm) {
          fail(f.opt, ": arm: no arm bus given (--arm or --arm-fd)");
        }
        f.fault.port = 0;
      } else {
        if (!base) {
          fail(f.opt, ": base: no base bus given (--base or --base-fd)");
        }
        f.fault.port = 1;
      }
      if (restart_after_s > 0.0) {
        f.fault.restart_after_ns = std::llround(restart_after_s * 1e9);
      }
    } else if (o.config.module_port[f.fault.module] == kNoPort) {
      fail(f.opt, ": module ", std::to_string(f.fault.module), " is not emulated (no ",
           (youbot::is_wheel_module(f.fault.module) ? "base" : "arm"), " bus given)");
    }
    o.faults.push_back(f.fault);
  }
  if (have_restart && !any_bus_off) {
    fail("--restart-after needs --bus-off");
  }
  result.ok = true;
  return result;
}

}  // namespace

EmulatorCliResult parse_emulator_args(const std::vector<std::string>& args) {
  try {
    return parse(args);
  } catch (const CliError& e) {
    EmulatorCliResult r;
    r.ok = false;
    r.error = e.what();
    return r;
  }
}

EmulatorCliResult parse_emulator_args(int argc, const char* const* argv) {
  std::vector<std::string> args;
  args.reserve(static_cast<std::size_t>(argc > 0 ? argc : 0));
  for (int i = 0; i < argc; ++i) {
    args.emplace_back(argv[i] != nullptr ? argv[i] : "");
  }
  return parse_emulator_args(args);
}

const char* emulator_usage() noexcept {
  return R"(usage: orbit-drive-emu BUSES [options]
Emulates the youBot's TMCL-over-CAN drive modules: wheels LF RF LB RB = 1..4 (base bus), arm
joints 1..5 = 5..9 and the gripper = 10 (arm bus). Request CAN id = module id, reply id = id + 256.
Buses (at least one):
  --arm IFACE | --arm-fd N     modules 5..10 on CAN interface IFACE / inherited fd N
  --base IFACE | --base-fd N   modules 1..4
  --bus IFACE | --bus-fd N     modules 1..10 on one bus (not with --arm/--base)
  (an fd carries one struct can_frame per datagram, e.g. a socketpair(SOCK_SEQPACKET) end)
Robot:
  --q q1,q2,q3,q4,q5   initial joint angles, rad, URDF convention (default: paper case 1 pose)
  --uncalibrated       encoders start with a per-joint zero offset, calibrated flag 0
Emulated sensors (seen from the emulated robot's pose: arm q from the joint motors, base pose
integrated from the wheel motors, starting at the scenario's base pose):
  --scenario FILE      scene and initial base pose (needed by the two options below)
  --config FILE        robot model (URDF) and sensor ranges (default: $ORBITD_CONFIG, else
                       orbitd's default configuration)
  --scip-link PATH     base laser: URG-04LX, SCIP 2.0 on a pty, symlink PATH, 100 ms scans
  --depth-socket PATH  wrist depth: 640x480 frames rendered at 30 Hz through orbit-depthd's
                       pipeline, one DepthPacket datagram per frame to PATH
  --scip-checksum-every N, --scip-truncate-every N   every N-th line / scan damaged
  --scip-stall-at S --scip-stall-for T    no scans for T s from S s after start
  --scip-unplug-at S [--scip-replug-after T]   pty gone at S s (back after T s)
  --depth-stop-at S    no depth packets from S s after start (the wrist goes stale)
Run:
  --duration S         exit after S seconds (default: until SIGINT/SIGTERM)
  --seed K             seed of the garbage draws (default 1)
  --stats              print per-module and sensor counters at exit
  -h, --help           this text
Faults (repeatable; @T = from T seconds after start, default 0):
  --no-reply N[@T]         module N stops answering
  --late N:US[@T]          module N answers US microseconds late
  --flags N:BITS[@T]       latch AP 156 BITS on module N (fault bits stop it; SAP 158 clears
                           them, SAP 29 clears I2t bit 17)
  --hold-flags N:BITS[@T]  the same, but nothing clears them
  --garbage N:PROB[@T]     each reply of N is garbage with probability PROB (wrong DLC, unknown
                           status, wrong module address, or an extra unsolicited reply)
  --bus-off arm|base|bus[@T]  error frame CAN_ERR_BUSOFF, then silence on that bus
  --restart-after S        a bus-off bus sends CAN_ERR_RESTARTED after S seconds and answers again
Prints "orbit-drive-emu: ready" once listening. Exit: 0 done/signal, 1 runtime error, 2 usage.
)";
}

}  // namespace orbit::sim
