// Loader and validator of config/orbitd.yaml. The schema below is the single list of keys: each
// entry names a dotted key path, its type, its admissible range, its default (only for keys the
// schema declares optional) and where the value goes in OrbitdConfig. Pair checks follow in a
// second table. Everything else is generic: walk the YAML tree, refuse unknown and duplicate keys,
// parse each scalar strictly, report the first problem as "file:line: key.path: what is wrong".
#include "orbit/fw/config.hpp"

#include "orbit/fw/yaml_values.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string_view>
#include <system_error>
#include <variant>
#include <vector>

namespace orbit::fw {
namespace {

using namespace yaml_values;  // ranges and node wording shared with the other loader

using C = OrbitdConfig;

using SetReal = void (*)(C&, double);
using SetInt = void (*)(C&, std::int64_t);
using SetBool = void (*)(C&, bool);
using SetFile = void (*)(C&, std::string);
using SetName = void (*)(C&, std::string,
                         int);  // int: unused tag, keeps the variant types distinct
using SetListItem = void (*)(C&, std::size_t, double);

struct Field {
  std::string_view path;
  Range range;             // for numbers and list items
  std::string_view deflt;  // YAML text of the default; empty = required
  std::variant<SetReal, SetInt, SetBool, SetFile, SetName, SetListItem> set;
  std::size_t list_length = 0;  // SetListItem only
};

// The schema. Units and meaning of every key are documented in config/orbitd.yaml.
// clang-format off
const std::vector<Field>& schema() {
  static const std::vector<Field> kSchema = {
    {"robot.urdf", {}, "", SetFile{[](C& c, std::string v) { c.robot.urdf = std::move(v); }}},
    {"robot.mecanum.wheel_radius", positive(0.5), "", SetReal{[](C& c, double v) { c.robot.mecanum.wheel_radius = v; }}},
    {"robot.mecanum.lx", positive(2.0), "", SetReal{[](C& c, double v) { c.robot.mecanum.lx = v; }}},
    {"robot.mecanum.ly", positive(2.0), "", SetReal{[](C& c, double v) { c.robot.mecanum.ly = v; }}},
    {"robot.base_max_velocity.vx", positive(2.0), "", SetReal{[](C& c, double v) { c.robot.base_max_velocity.vx = v; }}},
    {"robot.base_max_velocity.vy", positive(2.0), "", SetReal{[](C& c, double v) { c.robot.base_max_velocity.vy = v; }}},
    {"robot.base_max_velocity.wz", positive(4.0), "", SetReal{[](C& c, double v) { c.robot.base_max_velocity.wz = v; }}},
    {"robot.base_max_acceleration.vx", positive(5.0), "", SetReal{[](C& c, double v) { c.robot.base_max_acceleration.vx = v; }}},
    {"robot.base_max_acceleration.vy", positive(5.0), "", SetReal{[](C& c, double v) { c.robot.base_max_acceleration.vy = v; }}},
    {"robot.base_max_acceleration.wz", positive(10.0), "", SetReal{[](C& c, double v) { c.robot.base_max_acceleration.wz = v; }}},
    {"robot.arm_max_acceleration", positive(20.0), "", SetListItem{[](C& c, std::size_t i, double v) { c.robot.arm_max_acceleration[i] = v; }}, control::kArmJoints},
    {"robot.arm_velocity_scale", positive(1.0), "", SetReal{[](C& c, double v) { c.robot.arm_velocity_scale = v; }}},
    {"robot.wheel_max_velocity", positive(100.0), "16.21", SetReal{[](C& c, double v) { c.robot.wheel_max_velocity = v; }}},
    {"robot.wheel_max_acceleration", positive(100.0), "7.3", SetReal{[](C& c, double v) { c.robot.wheel_max_acceleration = v; }}},

    {"loop.period", positive(0.1), "0.004", SetReal{[](C& c, double v) { c.loop.period = v; }}},
    {"loop.rt_priority", closed(1, 99), "", SetInt{[](C& c, std::int64_t v) { c.loop.rt_priority = static_cast<int>(v); }}},
    {"loop.cpu", closed(0, 1023), "", SetInt{[](C& c, std::int64_t v) { c.loop.cpu = static_cast<int>(v); }}},
    {"loop.overrun_fault_count", closed(1, 1000), "", SetInt{[](C& c, std::int64_t v) { c.loop.overrun_fault_count = static_cast<int>(v); }}},

    {"control.k_e", positive(100.0), "", SetReal{[](C& c, double v) { c.control.k_e = v; }}},
    {"control.k_ie", positive(100.0), "", SetReal{[](C& c, double v) { c.control.k_ie = v; }}},
    {"control.q_diagonal", positive(1e6), "", SetListItem{[](C& c, std::size_t i, double v) { c.control.q_diagonal[i] = v; }}, control::kDofs},
    {"control.qp_max_iterations", closed(1, 10000), "", SetInt{[](C& c, std::int64_t v) { c.control.qp_max_iterations = static_cast<int>(v); }}},
    {"control.posture_gain", closed(0.0, 100.0), "0.5", SetReal{[](C& c, double v) { c.control.posture_gain = v; }}},
    {"control.task_weights.distance", positive(1e6), "", SetReal{[](C& c, double v) { c.control.task_weights.distance = v; }}},
    {"control.task_weights.centering", positive(1e6), "", SetReal{[](C& c, double v) { c.control.task_weights.centering = v; }}},
    {"control.task_weights.roll", positive(1e6), "", SetReal{[](C& c, double v) { c.control.task_weights.roll = v; }}},
    {"control.task_weights.operator_motion", positive(1e6), "", SetReal{[](C& c, double v) { c.control.task_weights.operator_motion = v; }}},
    {"control.task_weights.pan", positive(1e6), "", SetReal{[](C& c, double v) { c.control.task_weights.pan = v; }}},

    {"safety.z_min", closed(-1.0, 2.0), "", SetReal{[](C& c, double v) { c.safety.z_min = v; }}},
    {"safety.r_r", positive(5.0), "", SetReal{[](C& c, double v) { c.safety.r_r = v; }}},
    {"safety.r_min", positive(5.0), "", SetReal{[](C& c, double v) { c.safety.r_min = v; }}},
    {"safety.r_max", positive(5.0), "", SetReal{[](C& c, double v) { c.safety.r_max = v; }}},
    {"safety.sensor_object_min_distance", positive(5.0), "", SetReal{[](C& c, double v) { c.safety.sensor_object_min_distance = v; }}},
    {"safety.bound_margin", closed(0.0, 0.5), "0.005", SetReal{[](C& c, double v) { c.safety.bound_margin = v; }}},
    {"safety.obstacle_range", positive(20.0), "1.5", SetReal{[](C& c, double v) { c.safety.obstacle_range = v; }}},
    {"safety.joint_limit_margin", non_negative(0.5), "", SetReal{[](C& c, double v) { c.safety.joint_limit_margin = v; }}},
    {"safety.damper_gain", positive(100.0), "", SetReal{[](C& c, double v) { c.safety.damper_gain = v; }}},

    {"timeouts.operator_command", positive(10.0), "", SetReal{[](C& c, double v) { c.timeouts.operator_command = v; }}},
    {"timeouts.range_sensor_stale", positive(10.0), "", SetReal{[](C& c, double v) { c.timeouts.range_sensor_stale = v; }}},
    {"timeouts.object_lost", positive(60.0), "", SetReal{[](C& c, double v) { c.timeouts.object_lost = v; }}},
    {"timeouts.drive_missed_cycles", closed(1, 1000), "", SetInt{[](C& c, std::int64_t v) { c.timeouts.drive_missed_cycles = static_cast<int>(v); }}},

    {"sensors.wrist_depth.range_min", non_negative(20.0), "", SetReal{[](C& c, double v) { c.sensors.wrist_depth.range_min = v; }}},
    {"sensors.wrist_depth.range_max", positive(20.0), "", SetReal{[](C& c, double v) { c.sensors.wrist_depth.range_max = v; }}},
    {"sensors.scanner.range_min", non_negative(60.0), "", SetReal{[](C& c, double v) { c.sensors.scanner.range_min = v; }}},
    {"sensors.scanner.range_max", positive(60.0), "", SetReal{[](C& c, double v) { c.sensors.scanner.range_max = v; }}},

    {"sim.joint_lag", non_negative(1.0), "0.020", SetReal{[](C& c, double v) { c.sim.joint_lag = v; }}},
    {"sim.base_lag", non_negative(1.0), "", SetReal{[](C& c, double v) { c.sim.base_lag = v; }}},
    {"sim.joint_position_noise_std", non_negative(0.1), "0.0", SetReal{[](C& c, double v) { c.sim.joint_position_noise_std = v; }}},
    {"sim.range_noise_std", non_negative(0.5), "0.0", SetReal{[](C& c, double v) { c.sim.range_noise_std = v; }}},
    {"sim.odometry_position_noise_std", non_negative(0.5), "0.0", SetReal{[](C& c, double v) { c.sim.odometry_position_noise_std = v; }}},
    {"sim.odometry_heading_noise_std", non_negative(0.5), "0.0", SetReal{[](C& c, double v) { c.sim.odometry_heading_noise_std = v; }}},
    {"sim.seed", closed(0, 9.0e15), "1", SetInt{[](C& c, std::int64_t v) { c.sim.seed = static_cast<std::uint64_t>(v); }}},
    {"sim.quantization", {}, "false", SetBool{[](C& c, bool v) { c.sim.quantization = v; }}},

    {"operator.orbit_speed", positive(1.0), "0.1", SetReal{[](C& c, double v) { c.operator_input.orbit_speed = v; }}},
    {"operator.dolly_speed", positive(1.0), "0.1", SetReal{[](C& c, double v) { c.operator_input.dolly_speed = v; }}},
    {"operator.pan_linear_speed", positive(1.0), "0.1", SetReal{[](C& c, double v) { c.operator_input.pan_linear_speed = v; }}},
    {"operator.pan_angular_speed", positive(3.0), "0.3", SetReal{[](C& c, double v) { c.operator_input.pan_angular_speed = v; }}},
    {"operator.turbo_factor", closed(1.0, 5.0), "2.0", SetReal{[](C& c, double v) { c.operator_input.turbo_factor = v; }}},
    {"operator.status_rate", closed(1.0, 100.0), "20", SetReal{[](C& c, double v) { c.operator_input.status_rate = v; }}},

    {"object.depth_offset", closed(0.0, 1.0), "0.0", SetReal{[](C& c, double v) { c.object.depth_offset = v; }}},
    {"object.roi_half_angle", closed(0.01, 0.5), "0.14", SetReal{[](C& c, double v) { c.object.roi_half_angle = v; }}},
    {"object.min_inlier_fraction", closed(0.05, 1.0), "0.4", SetReal{[](C& c, double v) { c.object.min_inlier_fraction = v; }}},
    {"object.max_spread", closed(0.001, 0.2), "0.015", SetReal{[](C& c, double v) { c.object.max_spread = v; }}},
    {"object.jump_threshold", closed(0.005, 1.0), "0.03", SetReal{[](C& c, double v) { c.object.jump_threshold = v; }}},
    {"object.jump_frames", closed(1, 100), "3", SetInt{[](C& c, std::int64_t v) { c.object.jump_frames = static_cast<int>(v); }}},
    {"object.filter_gain", closed(0.01, 1.0), "0.3", SetReal{[](C& c, double v) { c.object.filter_gain = v; }}},

    {"scan_memory.max_points", closed(1, 32), "32", SetInt{[](C& c, std::int64_t v) { c.scan_memory.max_points = static_cast<int>(v); }}},
    {"scan_memory.cluster_radius", closed(0.005, 0.5), "0.05", SetReal{[](C& c, double v) { c.scan_memory.cluster_radius = v; }}},
    {"scan_memory.max_radius", closed(0.0, 0.5), "0.02", SetReal{[](C& c, double v) { c.scan_memory.max_radius = v; }}},
    {"scan_memory.memory_time", closed(0.1, 600.0), "10.0", SetReal{[](C& c, double v) { c.scan_memory.memory_time = v; }}},
    {"scan_memory.clear_margin", closed(0.0, 1.0), "0.05", SetReal{[](C& c, double v) { c.scan_memory.clear_margin = v; }}},
    {"scan_memory.max_distance", closed(0.1, 20.0), "2.0", SetReal{[](C& c, double v) { c.scan_memory.max_distance = v; }}},

    {"can.arm_interface", {}, "can0", SetName{[](C& c, std::string v, int) { c.can.arm_interface = std::move(v); }}},
    {"can.base_interface", {}, "can1", SetName{[](C& c, std::string v, int) { c.can.base_interface = std::move(v); }}},
    {"can.bitrate", closed(10000, 1000000), "1000000", SetInt{[](C& c, std::int64_t v) { c.can.bitrate = static_cast<int>(v); }}},
    {"can.max_bus_load", positive(1.0), "0.7", SetReal{[](C& c, double v) { c.can.max_bus_load = v; }}},
    {"can.reply_timeout", positive(0.1), "0.0015", SetReal{[](C& c, double v) { c.can.reply_timeout = v; }}},
    {"can.drive_timeout", closed(0.01, 10.0), "0.1", SetReal{[](C& c, double v) { c.can.drive_timeout = v; }}},
  };
  return kSchema;
}
// clang-format on

// Relations that must hold between two numeric keys, reported at the line of key a.
enum class Op { less, less_equal, greater };

struct PairRule {
  std::string_view a;
  Op op;
  std::string_view b;
  std::string_view why;
};

const std::vector<PairRule>& pair_rules() {
  static const std::vector<PairRule> kRules = {
      {"safety.r_min", Op::less, "safety.r_max", "the orbit distance range would be empty"},
      {"safety.sensor_object_min_distance", Op::less_equal, "safety.r_min",
       "the closest allowed orbit would violate the camera-object floor"},
      {"sensors.wrist_depth.range_min", Op::less, "sensors.wrist_depth.range_max",
       "the sensor range would be empty"},
      {"safety.sensor_object_min_distance", Op::greater, "sensors.wrist_depth.range_min",
       "the camera-object floor must be measurable"},
      {"safety.r_max", Op::less_equal, "sensors.wrist_depth.range_max",
       "the farthest orbit must be measurable"},
      {"sensors.scanner.range_min", Op::less, "sensors.scanner.range_max",
       "the sensor range would be empty"},
      {"can.reply_timeout", Op::less, "loop.period",
       "a device's replies must be in within the cycle"},
      {"can.drive_timeout", Op::greater, "loop.period",
       "the drives' watchdog would fire between two setpoints"},
      {"timeouts.operator_command", Op::greater, "loop.period",
       "a timeout must span more than one cycle"},
      {"timeouts.range_sensor_stale", Op::greater, "loop.period",
       "a timeout must span more than one cycle"},
      {"timeouts.object_lost", Op::greater, "loop.period",
       "a timeout must span more than one cycle"},
  };
  return kRules;
}

bool holds(Op op, double a, double b) {
  switch (op) {
    case Op::less:
      return a < b;
    case Op::less_equal:
      return a <= b;
    case Op::greater:
      return a > b;
  }
  return false;
}

std::string_view symbol(Op op) {
  switch (op) {
    case Op::less:
      return "<";
    case Op::less_equal:
      return "<=";
    case Op::greater:
      return ">";
  }
  return "?";
}

// Reports problems with the file name and 1-based line baked in.
class Reporter {
 public:
  explicit Reporter(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(int line, std::string_view key, const std::string& what) const {
    throw ConfigError(file_ + ":" + std::to_string(line) + ": " + std::string(key) + ": " + what);
  }
  [[noreturn]] void fail(const YAML::Node& at, std::string_view key,
                         const std::string& what) const {
    fail(at.Mark().line + 1, key, what);
  }

 private:
  std::string file_;
};

constexpr std::string_view kDocument = "<document>";

// A key found in the file: its value node and the line of the key itself.
struct Found {
  YAML::Node value;
  int line = 0;
};

double parse_real(const Reporter& rep, const Found& f, std::string_view key) {
  if (!plain_scalar(f.value)) {
    rep.fail(f.line, key, "expected a number, got " + kind_of(f.value));
  }
  std::string_view s = f.value.Scalar();
  if (yaml_non_finite(s)) {
    rep.fail(f.line, key, "must be a finite number, got " + kind_of(f.value));
  }
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
  }
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc{} || res.ptr != s.data() + s.size()) {
    rep.fail(f.line, key, "expected a number, got " + kind_of(f.value));
  }
  if (!std::isfinite(v)) {
    rep.fail(f.line, key, "must be a finite number, got " + kind_of(f.value));
  }
  return v;
}

double check_range(const Reporter& rep, int line, std::string_view key, const Range& r, double v) {
  if (!contains(r, v)) {
    rep.fail(line, key, "must be " + describe(r) + ", got " + fmt(v));
  }
  return v;
}

std::int64_t parse_int(const Reporter& rep, const Found& f, std::string_view key) {
  if (!plain_scalar(f.value)) {
    rep.fail(f.line, key, "expected an integer, got " + kind_of(f.value));
  }
  std::string_view s = f.value.Scalar();
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
  }
  std::int64_t v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc{} || res.ptr != s.data() + s.size()) {
    rep.fail(f.line, key, "expected an integer, got " + kind_of(f.value));
  }
  return v;
}

bool parse_bool(const Reporter& rep, const Found& f, std::string_view key) {
  static const std::set<std::string_view> kTrue = {"true", "True", "TRUE"};
  static const std::set<std::string_view> kFalse = {"false", "False", "FALSE"};
  if (plain_scalar(f.value)) {
    if (kTrue.count(f.value.Scalar()) != 0) {
      return true;
    }
    if (kFalse.count(f.value.Scalar()) != 0) {
      return false;
    }
  }
  rep.fail(f.line, key, "expected true or false, got " + kind_of(f.value));
}

// A Linux network interface name: 1..15 characters (IFNAMSIZ - 1), none of them '/', ':' or
// white space (what the kernel's dev_valid_name refuses).
std::string parse_interface_name(const Reporter& rep, const Found& f, std::string_view key) {
  if (!plain_scalar(f.value)) {
    rep.fail(f.line, key, "expected a network interface name, got " + kind_of(f.value));
  }
  const std::string& name = f.value.Scalar();
  constexpr std::size_t kMaxName = 15;
  const bool bad_char = name.find_first_of("/: \t\n") != std::string::npos;
  if (name.empty() || name.size() > kMaxName || bad_char || name == "." || name == "..") {
    rep.fail(f.line, key,
             "'" + name +
                 "' is not a network interface name (1-15 characters, no '/', ':' or "
                 "spaces)");
  }
  return name;
}

std::string parse_file(const Reporter& rep, const Found& f, std::string_view key,
                       const std::filesystem::path& base_dir) {
  if (!f.value.IsScalar() || f.value.Scalar().empty()) {
    rep.fail(f.line, key, "expected a file path, got " + kind_of(f.value));
  }
  std::filesystem::path p(f.value.Scalar());
  if (p.is_relative()) {
    p = base_dir / p;
  }
  p = p.lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    rep.fail(f.line, key, "file not found: " + p.string());
  }
  return p.string();
}

// Every section (a proper prefix of a field path) mapped to whether any field below it is required.
std::map<std::string, bool, std::less<>> sections() {
  std::map<std::string, bool, std::less<>> out;
  for (const Field& f : schema()) {
    for (std::size_t dot = f.path.find('.'); dot != std::string_view::npos;
         dot = f.path.find('.', dot + 1)) {
      bool& required = out[std::string(f.path.substr(0, dot))];
      required = required || f.deflt.empty();
    }
  }
  return out;
}

// Walks the document, recording each key's node and line; refuses unknown and duplicate keys and
// scalars where a section belongs.
void flatten(const Reporter& rep, const YAML::Node& map, const std::string& prefix,
             const std::map<std::string, bool, std::less<>>& secs,
             const std::set<std::string_view>& leaves, std::map<std::string, Found>& out) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string name = it->first.Scalar();
    std::string path = prefix;
    if (!path.empty()) {
      path += '.';
    }
    path += name;
    const int line = it->first.Mark().line + 1;
    const bool is_section = secs.count(path) != 0;
    if (!is_section && leaves.count(path) == 0) {
      rep.fail(line, path, "unknown key");
    }
    if (out.count(path) != 0) {
      rep.fail(line, path, "duplicate key");
    }
    out[path] = Found{it->second, line};
    if (is_section) {
      if (!it->second.IsMap()) {
        rep.fail(line, path, "expected a mapping of keys, got " + kind_of(it->second));
      }
      flatten(rep, it->second, path, secs, leaves, out);
    }
  }
}

std::string parent_of(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? std::string() : std::string(path.substr(0, dot));
}

YAML::Node load_document(const Reporter& rep, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    rep.fail(1, kDocument, "cannot read the file (missing or not a regular file)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    rep.fail(e.mark.line + 1, kDocument, "YAML syntax error: " + e.msg);
  } catch (const YAML::BadFile&) {
    rep.fail(1, kDocument, "cannot read the file");
  }
  if (!root || root.IsNull()) {
    rep.fail(1, kDocument, "the file is empty");
  }
  if (!root.IsMap()) {
    rep.fail(root, kDocument, "expected a mapping of sections, got " + kind_of(root));
  }
  return root;
}

}  // namespace

OrbitdConfig load_config(const std::string& path) {
  const Reporter rep(path);
  const YAML::Node root = load_document(rep, path);

  const auto secs = sections();
  std::set<std::string_view> leaves;
  for (const Field& f : schema()) {
    leaves.insert(f.path);
  }
  std::map<std::string, Found> found;
  flatten(rep, root, "", secs, leaves, found);

  // Line of the nearest present ancestor: where a missing key should have been written.
  const auto anchor_line = [&](std::string_view key) {
    for (std::string p = parent_of(key); !p.empty(); p = parent_of(p)) {
      if (auto it = found.find(p); it != found.end()) {
        return it->second.line;
      }
    }
    return 1;
  };
  for (const auto& [sec, required] : secs) {
    if (required && found.count(sec) == 0) {
      rep.fail(anchor_line(sec), sec, "missing required section");
    }
  }

  OrbitdConfig cfg;
  cfg.source = path;
  const std::filesystem::path base_dir = std::filesystem::path(path).parent_path();
  std::map<std::string_view, std::pair<double, int>> numbers;  // for the pair rules

  for (const Field& field : schema()) {
    const std::string_view key = field.path;
    Found f;
    if (auto it = found.find(std::string(key)); it != found.end()) {
      f = it->second;
    } else if (!field.deflt.empty()) {
      f = Found{YAML::Load(std::string(field.deflt)), anchor_line(key)};
    } else {
      rep.fail(anchor_line(key), key, "missing required key");
    }
    std::visit(
        [&](auto set) {
          using S = decltype(set);
          if constexpr (std::is_same_v<S, SetReal>) {
            const double v = check_range(rep, f.line, key, field.range, parse_real(rep, f, key));
            numbers[key] = {v, f.line};
            set(cfg, v);
          } else if constexpr (std::is_same_v<S, SetInt>) {
            const auto v = parse_int(rep, f, key);
            check_range(rep, f.line, key, field.range, static_cast<double>(v));
            numbers[key] = {static_cast<double>(v), f.line};
            set(cfg, v);
          } else if constexpr (std::is_same_v<S, SetBool>) {
            set(cfg, parse_bool(rep, f, key));
          } else if constexpr (std::is_same_v<S, SetFile>) {
            set(cfg, parse_file(rep, f, key, base_dir));
          } else if constexpr (std::is_same_v<S, SetName>) {
            set(cfg, parse_interface_name(rep, f, key), 0);
          } else {
            if (!f.value.IsSequence()) {
              rep.fail(f.line, key,
                       "expected a sequence of " + std::to_string(field.list_length) +
                           " numbers, got " + kind_of(f.value));
            }
            if (f.value.size() != field.list_length) {
              rep.fail(f.line, key,
                       "expected " + std::to_string(field.list_length) + " numbers, got " +
                           std::to_string(f.value.size()));
            }
            for (std::size_t i = 0; i < field.list_length; ++i) {
              const std::string item_key = std::string(key) + "[" + std::to_string(i) + "]";
              const Found item{f.value[i], f.value[i].Mark().line + 1};
              set(cfg, i,
                  check_range(rep, item.line, item_key, field.range,
                              parse_real(rep, item, item_key)));
            }
          }
        },
        field.set);
  }

  for (const PairRule& rule : pair_rules()) {
    const auto [a, line] = numbers.at(rule.a);
    const double b = numbers.at(rule.b).first;
    if (!holds(rule.op, a, b)) {
      rep.fail(line, rule.a,
               "must be " + std::string(symbol(rule.op)) + " " + std::string(rule.b) + " (" +
                   fmt(a) + " vs " + fmt(b) + "): " + std::string(rule.why));
    }
  }
  return cfg;
}

}  // namespace orbit::fw
