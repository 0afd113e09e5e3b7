// Loader and validator of scenario files (config/scenarios/README.md), and the evaluation of the
// operator profiles. The loader walks the YAML tree top-down: every mapping is first checked
// against the keys it may hold (unknown and duplicate keys refused), then each value is parsed
// strictly and range-checked, then the relations between values; the first problem is reported as
// "file:line: key.path: what is wrong". Profile::at/active run on the real-time path: no heap,
// no exceptions, bounded loops.
#include "orbit/fw/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <system_error>
#include <utility>

#include "orbit/fw/yaml_values.hpp"
#include "orbit/sim/scene.hpp"

namespace orbit::fw {

// ---------------------------------------------------------------------------------------------
// Profiles (real-time path)

bool Profile::active(double t) const noexcept {
  // Written so that a NaN t compares false everywhere and is "not driven".
  if (kind == ProfileKind::none || !(t >= start && t < end)) {
    return false;
  }
  if (kind == ProfileKind::steps) {
    return step_count > 0 && t >= times[0];
  }
  return true;
}

double Profile::at(double t) const noexcept {
  if (!active(t)) {
    return 0.0;
  }
  switch (kind) {
    case ProfileKind::constant:
      return value;
    case ProfileKind::steps: {
      // Clamped so a hand-built Profile with a bad count cannot index out of the arrays.
      const int n = std::min(step_count, kMaxProfileSteps);
      int i = 0;
      while (i + 1 < n && t >= times[static_cast<std::size_t>(i) + 1]) {
        ++i;
      }
      return values[static_cast<std::size_t>(i)];
    }
    case ProfileKind::sine:
      if (!(period > 0.0)) {
        return offset;
      }
      return offset + amplitude * std::sin(2.0 * std::numbers::pi * (t - start) / period + phase);
    case ProfileKind::ramp:
      // active() guarantees start <= t < end; an infinite end (refused by the loader) holds `from`.
      if (!std::isfinite(end)) {
        return from;
      }
      return from + (to - from) * ((t - start) / (end - start));
    case ProfileKind::none:
      break;
  }
  return 0.0;
}

std::int64_t cycle_count(double duration, double period) noexcept {
  if (!std::isfinite(duration) || !std::isfinite(period) || !(duration > 0.0) || !(period > 0.0)) {
    return 0;
  }
  const double q = duration / period;
  // Above the range an int64 holds: saturate rather than convert out of range (UB).
  if (!(q < 9.0e18)) {
    return std::numeric_limits<std::int64_t>::max();
  }
  const double nearest = std::round(q);
  const bool integral = std::abs(q - nearest) <= 1e-9 * std::max(1.0, nearest);
  return static_cast<std::int64_t>(integral ? nearest : std::ceil(q));
}

// ---------------------------------------------------------------------------------------------
// Loader (init only)

namespace {

using namespace yaml_values;  // ranges and node wording shared with the other loader

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::string_view kDocument = "<document>";

// Sanity bounds, not tuning advice (README: "ranges").
constexpr Range kDuration = positive(86400.0);      // s
constexpr Range kPeriod = positive(0.1);            // s
constexpr Range kPosition = closed(-100.0, 100.0);  // m, world coordinates
constexpr Range kAngle = closed(-kTwoPi, kTwoPi);   // rad
constexpr Range kCubeEdge = positive(5.0);          // m
constexpr Range kRadius = positive(10.0);           // m
constexpr Range kHeight = positive(100.0);          // m
constexpr Range kTime = non_negative(86400.0);      // s, from the start of the run
constexpr Range kSinePeriod = positive(86400.0);    // s

// One value of the file: its node, its dotted key path and the 1-based line of its key (of the
// item itself inside a sequence). Every failure goes through fail() so the format is one.
struct Entry {
  const std::string* file = nullptr;
  YAML::Node node;
  std::string path;
  int line = 1;

  [[noreturn]] void fail(const std::string& what) const { fail_at(line, path, what); }
  [[noreturn]] void fail_at(int at_line, std::string_view key, const std::string& what) const {
    throw ConfigError(*file + ":" + std::to_string(at_line) + ": " + std::string(key) + ": " +
                      what);
  }
  std::string child_path(std::string_view key) const {
    return path == kDocument ? std::string(key) : path + "." + std::string(key);
  }
  Entry item(std::size_t i) const {
    const YAML::Node n = node[i];
    return Entry{file, n, path + "[" + std::to_string(i) + "]", n.Mark().line + 1};
  }
};

// A mapping whose keys have been checked against the ones it may hold.
class Map {
 public:
  Map(const Entry& e, std::initializer_list<std::string_view> allowed) : self_(e) {
    if (!e.node.IsMap()) {
      e.fail("expected a mapping of keys, got " + kind_of(e.node));
    }
    for (auto it = e.node.begin(); it != e.node.end(); ++it) {
      const std::string name = it->first.IsScalar() ? it->first.Scalar() : std::string();
      const int key_line = it->first.Mark().line + 1;
      const std::string path = e.child_path(name);
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        e.fail_at(key_line, path, "unknown key");
      }
      if (entries_.count(name) != 0) {
        e.fail_at(key_line, path, "duplicate key");
      }
      entries_.emplace(name, Entry{e.file, it->second, path, key_line});
    }
  }
  const Entry& self() const { return self_; }
  bool has(std::string_view key) const { return entries_.count(std::string(key)) != 0; }
  std::optional<Entry> find(std::string_view key) const {
    const auto it = entries_.find(std::string(key));
    if (it == entries_.end()) {
      return std::nullopt;
    }
    return it->second;
  }
  // Missing keys are reported at the line of the mapping's own key: where they belong.
  Entry get(std::string_view key) const {
    if (auto e = find(key)) {
      return *e;
    }
    self_.fail_at(self_.line, self_.child_path(key), "missing required key");
  }

 private:
  Entry self_;
  std::map<std::string, Entry> entries_;
};

double real(const Entry& e, const Range& r) {
  if (!plain_scalar(e.node)) {
    e.fail("expected a number, got " + kind_of(e.node));
  }
  std::string_view s = e.node.Scalar();
  if (yaml_non_finite(s)) {
    e.fail("must be a finite number, got " + kind_of(e.node));
  }
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
  }
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc{} || res.ptr != s.data() + s.size()) {
    e.fail("expected a number, got " + kind_of(e.node));
  }
  if (!std::isfinite(v)) {
    e.fail("must be a finite number, got " + kind_of(e.node));
  }
  if (!contains(r, v)) {
    e.fail("must be " + describe(r) + ", got " + fmt(v));
  }
  return v;
}

double real_or(const Map& m, std::string_view key, const Range& r, double deflt) {
  const auto e = m.find(key);
  return e ? real(*e, r) : deflt;
}

// A sequence of min_n..max_n numbers, each in r.
std::vector<double> reals(const Entry& e, std::size_t min_n, std::size_t max_n, const Range& r) {
  const std::string count = min_n == max_n ? std::to_string(min_n)
                                           : std::to_string(min_n) + " to " + std::to_string(max_n);
  if (!e.node.IsSequence()) {
    e.fail("expected a sequence of " + count + " numbers, got " + kind_of(e.node));
  }
  if (e.node.size() < min_n || e.node.size() > max_n) {
    e.fail("expected " + count + " numbers, got " + std::to_string(e.node.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < e.node.size(); ++i) {
    out.push_back(real(e.item(i), r));
  }
  return out;
}

std::string word(const Entry& e, std::initializer_list<std::string_view> allowed) {
  std::string list;
  for (const auto w : allowed) {
    list += (list.empty() ? "" : ", ") + std::string(w);
  }
  if (!plain_scalar(e.node) ||
      std::find(allowed.begin(), allowed.end(), e.node.Scalar()) == allowed.end()) {
    e.fail("expected one of " + list + ", got " + kind_of(e.node));
  }
  return e.node.Scalar();
}

// "must be < other (a vs b): why", the form config.cpp uses for pair rules.
[[noreturn]] void fail_relation(const Entry& e, std::string_view op, std::string_view other,
                                double a, double b, std::string_view why) {
  e.fail("must be " + std::string(op) + " " + std::string(other) + " (" + fmt(a) + " vs " + fmt(b) +
         "): " + std::string(why));
}

// ---- operator channels

struct ChannelSpec {
  std::string_view name;
  Range range;  // of every value the profile can take
};
constexpr Range kLinearVelocity = closed(-2.0, 2.0);   // m/s
constexpr Range kAngularVelocity = closed(-4.0, 4.0);  // rad/s
constexpr Range kDistance = positive(5.0);             // m, r_d

void parse_steps(const Map& ch, const Entry& e, const ChannelSpec& spec, Profile& p) {
  const Map steps(e, {"times", "values"});
  const Entry times_e = steps.get("times");
  const Entry values_e = steps.get("values");
  const auto max_n = static_cast<std::size_t>(kMaxProfileSteps);
  const std::vector<double> times = reals(times_e, 1, max_n, kTime);
  const std::vector<double> values = reals(values_e, 1, max_n, spec.range);
  if (values.size() != times.size()) {
    values_e.fail("expected as many values as times (" + std::to_string(times.size()) + "), got " +
                  std::to_string(values.size()));
  }
  const std::string start_key = ch.self().child_path("start");
  const std::string end_key = ch.self().child_path("end");
  for (std::size_t i = 0; i < times.size(); ++i) {
    const Entry t = times_e.item(i);
    if (i == 0 && times[0] < p.start) {
      fail_relation(t, ">=", start_key, times[0], p.start, "a step before the channel starts");
    }
    if (i > 0 && times[i] <= times[i - 1]) {
      fail_relation(t, ">", times_e.path + "[" + std::to_string(i - 1) + "]", times[i],
                    times[i - 1], "steps times must increase strictly");
    }
    if (times[i] >= p.end) {
      fail_relation(t, "<", end_key, times[i], p.end, "a step after the channel ends");
    }
    p.times[i] = times[i];
    p.values[i] = values[i];
  }
  p.step_count = static_cast<int>(times.size());
}

void parse_sine(const Entry& e, const ChannelSpec& spec, Profile& p) {
  const Map sine(e, {"amplitude", "period", "phase", "offset"});
  const Entry amplitude_e = sine.get("amplitude");
  p.amplitude = real(amplitude_e, non_negative());
  p.period = real(sine.get("period"), kSinePeriod);
  p.phase = real_or(sine, "phase", kAngle, 0.0);
  p.offset = real_or(sine, "offset", spec.range, 0.0);
  const double lo = p.offset - p.amplitude;
  const double hi = p.offset + p.amplitude;
  if (!contains(spec.range, lo) || !contains(spec.range, hi)) {
    amplitude_e.fail("offset ± amplitude must stay " + describe(spec.range) + ", got [" + fmt(lo) +
                     ", " + fmt(hi) + "]");
  }
}

Profile parse_channel(const Entry& e, const ChannelSpec& spec, double duration) {
  static constexpr std::array<std::string_view, 4> kKinds = {"constant", "steps", "sine", "ramp"};
  const Map ch(e, {"constant", "steps", "sine", "ramp", "start", "end"});
  std::optional<Entry> kind_e;
  std::string_view kind;  // names one of kKinds, which outlive it
  for (const std::string_view k : kKinds) {
    const auto found = ch.find(k);
    if (!found) {
      continue;
    }
    if (kind_e) {
      found->fail("a channel takes exactly one of constant, steps, sine, ramp; " + kind_e->path +
                  " is already given");
    }
    kind_e = found;
    kind = k;
  }
  if (!kind_e) {
    e.fail("expected exactly one of constant, steps, sine, ramp");
  }

  Profile p;
  const auto start_e = ch.find("start");
  const auto end_e = ch.find("end");
  if (start_e) {
    p.start = real(*start_e, kTime);
    if (p.start >= duration) {
      fail_relation(*start_e, "<", "duration", p.start, duration,
                    "the channel would never be driven");
    }
  }
  if (end_e) {
    p.end = real(*end_e, positive(kTime.hi));
    if (p.end <= p.start) {
      fail_relation(*end_e, ">", ch.self().child_path("start"), p.end, p.start,
                    "the channel would never be driven");
    }
  }

  if (kind == "constant") {
    p.kind = ProfileKind::constant;
    p.value = real(*kind_e, spec.range);
  } else if (kind == "steps") {
    p.kind = ProfileKind::steps;
    parse_steps(ch, *kind_e, spec, p);
  } else if (kind == "sine") {
    p.kind = ProfileKind::sine;
    parse_sine(*kind_e, spec, p);
  } else {
    p.kind = ProfileKind::ramp;
    const Map ramp(*kind_e, {"from", "to"});
    p.from = real(ramp.get("from"), spec.range);
    p.to = real(ramp.get("to"), spec.range);
    if (!end_e) {
      e.fail_at(e.line, ch.self().child_path("end"),
                "missing required key: a ramp needs a finite end");
    }
  }
  return p;
}

void parse_operator(const Entry& e, Scenario& s) {
  if (e.node.IsNull()) {
    return;  // "operator:" with every channel commented out
  }
  const Map op(e, {"vx", "vy", "vz", "wx", "wy", "wz", "r_d"});
  const bool orbit = s.mode == ScenarioMode::orbit;
  for (const auto name : {"vx", "wx", "wy", "wz"}) {
    if (const auto ch = op.find(name); ch && orbit) {
      ch->fail("is a pan channel, but this scenario's mode is orbit");
    }
  }
  if (const auto ch = op.find("r_d"); ch && !orbit) {
    ch->fail("is an orbit channel, but this scenario's mode is pan");
  }

  const auto channel = [&](std::string_view name, const Range& range) {
    const auto ch = op.find(name);
    return ch ? parse_channel(*ch, ChannelSpec{name, range}, s.duration) : Profile{};
  };
  if (orbit) {
    s.orbit_vy = channel("vy", kLinearVelocity);
    s.orbit_vz = channel("vz", kLinearVelocity);
    s.orbit_r_d = channel("r_d", kDistance);
  } else {
    for (std::size_t i = 0; i < kPanChannelNames.size(); ++i) {
      s.pan[i] = channel(kPanChannelNames[i], i < 3 ? kLinearVelocity : kAngularVelocity);
    }
  }
}

// ---- robot, scene, limits

void parse_robot(const Entry& e, Scenario& s) {
  const Map robot(e, {"base", "arm"});
  const Map base(robot.get("base"), {"x", "y", "theta"});
  s.base.x = real(base.get("x"), kPosition);
  s.base.y = real(base.get("y"), kPosition);
  s.base.theta = real(base.get("theta"), kAngle);
  const std::vector<double> q =
      reals(robot.get("arm"), control::kArmJoints, control::kArmJoints, kAngle);
  for (int i = 0; i < control::kArmJoints; ++i) {
    s.q[i] = q[static_cast<std::size_t>(i)];
  }
}

void parse_obstacles(const Entry& e, Scenario& s) {
  if (e.node.IsNull()) {
    return;  // "obstacles:" with every item commented out
  }
  if (!e.node.IsSequence()) {
    e.fail("expected a sequence of obstacles, got " + kind_of(e.node));
  }
  for (std::size_t i = 0; i < e.node.size(); ++i) {
    const Entry item = e.item(i);
    if (!item.node.IsMap()) {
      item.fail("expected a mapping of keys, got " + kind_of(item.node));
    }
    const bool point = item.node["point"].IsDefined();
    const bool cylinder = item.node["cylinder"].IsDefined();
    if (point == cylinder) {
      item.fail("expected exactly one of point, cylinder");
    }
    if (point) {
      const Map m(item, {"point"});
      const std::vector<double> xy = reals(m.get("point"), 2, 2, kPosition);
      s.points.push_back({xy[0], xy[1]});
    } else {
      const Map m(item, {"cylinder", "radius", "height"});
      const std::vector<double> xy = reals(m.get("cylinder"), 2, 2, kPosition);
      ScenarioCylinder c;
      c.x = xy[0];
      c.y = xy[1];
      c.radius = real(m.get("radius"), kRadius);
      c.height = real_or(m, "height", kHeight, kInf);
      s.cylinders.push_back(c);
    }
  }
  // The simulator's fixed capacities (DESIGN §3): refused here rather than at set-up.
  if (s.points.size() > static_cast<std::size_t>(sim::kMaxPointObstacles)) {
    e.fail("at most " + std::to_string(sim::kMaxPointObstacles) +
           " point obstacles (the simulator's capacity), got " + std::to_string(s.points.size()));
  }
  if (s.cylinders.size() > static_cast<std::size_t>(sim::kMaxCylinders)) {
    e.fail("at most " + std::to_string(sim::kMaxCylinders) +
           " cylinders (the simulator's capacity), got " + std::to_string(s.cylinders.size()));
  }
}

void parse_scene(const Entry& e, Scenario& s) {
  const Map scene(e, {"cube", "obstacles"});
  const Map cube(scene.get("cube"), {"center", "edge", "yaw"});
  const std::vector<double> c = reals(cube.get("center"), 3, 3, kPosition);
  s.cube_center = Eigen::Vector3d(c[0], c[1], c[2]);
  s.cube_edge = real(cube.get("edge"), kCubeEdge);
  s.cube_yaw = real_or(cube, "yaw", kAngle, 0.0);
  if (const auto obstacles = scene.find("obstacles")) {
    parse_obstacles(*obstacles, s);
  }
}

void parse_limits(const Entry& e, Scenario& s) {
  const Map limits(e, {"z_min", "r_r", "r_min", "r_max"});
  s.z_min = real(limits.get("z_min"), closed(-1.0, 2.0));
  s.r_r = real(limits.get("r_r"), positive(5.0));
  const Entry r_min_e = limits.get("r_min");
  s.r_min = real(r_min_e, positive(5.0));
  s.r_max = real(limits.get("r_max"), positive(5.0));
  if (!(s.r_min < s.r_max)) {
    fail_relation(r_min_e, "<", "limits.r_max", s.r_min, s.r_max,
                  "the orbit distance range would be empty");
  }
}

YAML::Node load_document(const std::string& path) {
  const Entry doc{&path, YAML::Node(), std::string(kDocument), 1};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    doc.fail("cannot read the file (missing or not a regular file)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    doc.fail_at(e.mark.line + 1, kDocument, "YAML syntax error: " + e.msg);
  } catch (const YAML::BadFile&) {
    doc.fail("cannot read the file");
  }
  if (!root || root.IsNull()) {
    doc.fail("the file is empty");
  }
  return root;
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  const Entry doc{&path, load_document(path), std::string(kDocument), 1};
  const Map root(doc,
                 {"duration", "period", "mode", "pivot", "robot", "scene", "limits", "operator"});
  Scenario s;
  s.source = path;

  const Entry duration_e = root.get("duration");
  s.duration = real(duration_e, kDuration);
  s.period = real(root.get("period"), kPeriod);
  const std::int64_t cycles = cycle_count(s.duration, s.period);
  if (cycles > kMaxScenarioCycles) {
    duration_e.fail("must span at most " + std::to_string(kMaxScenarioCycles) +
                    " cycles of period (" + fmt(s.period) + " s), got " + std::to_string(cycles));
  }
  s.mode =
      word(root.get("mode"), {"orbit", "pan"}) == "orbit" ? ScenarioMode::orbit : ScenarioMode::pan;
  if (const auto pivot = root.find("pivot")) {
    s.pivot = word(*pivot, {"known", "estimated"}) == "known" ? ScenarioPivot::known
                                                              : ScenarioPivot::estimated;
  }
  parse_robot(root.get("robot"), s);
  parse_scene(root.get("scene"), s);
  parse_limits(root.get("limits"), s);
  parse_operator(root.get("operator"), s);
  return s;
}

}  // namespace orbit::fw
