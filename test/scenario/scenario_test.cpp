// load_scenario: a compact base file loads into every field; each broken mutation of it is refused
// with the exact "file:line: key.path: what is wrong" message; every shipped
// config/scenarios/*.yaml loads. Line numbers are fixed by kBase below, not by any shipped file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "orbit/fw/scenario.hpp"

namespace orbit::fw {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kBase = {
    /* 1 */ "duration: 30.0",
    /* 2 */ "period: 0.004",
    /* 3 */ "mode: orbit",
    /* 4 */ "robot:",
    /* 5 */ "  base: {x: 0.1, y: -0.2, theta: 0.3}",
    /* 6 */ "  arm: [2.967, 1.833, -1.326, 1.876, 2.923]",
    /* 7 */ "scene:",
    /* 8 */ "  cube: {center: [1.0, 0.0, 0.1], edge: 0.2, yaw: 0.3}",
    /* 9 */ "  obstacles:",
    /* 10 */ "    - {point: [0.5, 0.8]}",
    /* 11 */ "    - {cylinder: [0.3, -0.7], radius: 0.1, height: 0.5}",
    /* 12 */ "limits: {z_min: 0.10, r_r: 0.15, r_min: 0.3, r_max: 0.9}",
    /* 13 */ "operator:",
    /* 14 */
    "  vy: {sine: {amplitude: 0.08, period: 20.0, phase: 0.5, offset: 0.01}, start: 2.0, end: "
    "28.0}",
    /* 15 */ "  r_d: {steps: {times: [1.0, 10.0, 20.0], values: [0.5, 0.6, 0.45]}}",
    /* 16 */ "  vz: {constant: 0.03, start: 2.0, end: 12.0}",
};

// Line n (1-based) replaced by text (which may hold several lines, or be nullopt to delete it).
using Edits = std::map<int, std::optional<std::string>>;

std::string render(const Edits& edits) {
  std::string out;
  for (int n = 1; n <= static_cast<int>(kBase.size()); ++n) {
    const auto it = edits.find(n);
    if (it == edits.end()) {
      out += kBase[static_cast<std::size_t>(n - 1)] + "\n";
    } else if (it->second) {
      out += *it->second + "\n";
    }
  }
  return out;
}

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("orbit_scenario_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

std::string error_of(const std::string& path) {
  try {
    (void)load_scenario(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string seq(int n, double first, double step) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += (i ? ", " : "") + std::to_string(first + step * i);
  return out + "]";
}

TEST(ScenarioBase, LoadsEveryValueIntoItsField) {
  const TempDir tmp;
  const std::string path = tmp.write("base.yaml", render({}));
  const Scenario s = load_scenario(path);
  EXPECT_EQ(s.source, path);
  EXPECT_EQ(s.duration, 30.0);
  EXPECT_EQ(s.period, 0.004);
  EXPECT_EQ(s.mode, ScenarioMode::orbit);
  EXPECT_EQ(s.base.x, 0.1);
  EXPECT_EQ(s.base.y, -0.2);
  EXPECT_EQ(s.base.theta, 0.3);
  EXPECT_EQ(s.q[0], 2.967);
  EXPECT_EQ(s.q[2], -1.326);
  EXPECT_EQ(s.q[4], 2.923);
  EXPECT_EQ(s.cube_center, Eigen::Vector3d(1.0, 0.0, 0.1));
  EXPECT_EQ(s.cube_edge, 0.2);
  EXPECT_EQ(s.cube_yaw, 0.3);
  ASSERT_EQ(s.points.size(), 1u);
  EXPECT_EQ(s.points[0].x, 0.5);
  EXPECT_EQ(s.points[0].y, 0.8);
  ASSERT_EQ(s.cylinders.size(), 1u);
  EXPECT_EQ(s.cylinders[0].x, 0.3);
  EXPECT_EQ(s.cylinders[0].y, -0.7);
  EXPECT_EQ(s.cylinders[0].radius, 0.1);
  EXPECT_EQ(s.cylinders[0].height, 0.5);
  EXPECT_EQ(s.z_min, 0.10);
  EXPECT_EQ(s.r_r, 0.15);
  EXPECT_EQ(s.r_min, 0.3);
  EXPECT_EQ(s.r_max, 0.9);

  EXPECT_EQ(s.orbit_vy.kind, ProfileKind::sine);
  EXPECT_EQ(s.orbit_vy.amplitude, 0.08);
  EXPECT_EQ(s.orbit_vy.period, 20.0);
  EXPECT_EQ(s.orbit_vy.phase, 0.5);
  EXPECT_EQ(s.orbit_vy.offset, 0.01);
  EXPECT_EQ(s.orbit_vy.start, 2.0);
  EXPECT_EQ(s.orbit_vy.end, 28.0);

  EXPECT_EQ(s.orbit_r_d.kind, ProfileKind::steps);
  ASSERT_EQ(s.orbit_r_d.step_count, 3);
  EXPECT_EQ(s.orbit_r_d.times[1], 10.0);
  EXPECT_EQ(s.orbit_r_d.values[2], 0.45);
  EXPECT_EQ(s.orbit_r_d.start, 0.0);                                    // default
  EXPECT_EQ(s.orbit_r_d.end, std::numeric_limits<double>::infinity());  // default

  EXPECT_EQ(s.orbit_vz.kind, ProfileKind::constant);
  EXPECT_EQ(s.orbit_vz.value, 0.03);
  EXPECT_EQ(s.orbit_vz.start, 2.0);
  EXPECT_EQ(s.orbit_vz.end, 12.0);
  for (const Profile& p : s.pan) EXPECT_EQ(p.kind, ProfileKind::none);
}

TEST(ScenarioBase, OptionalKeysTakeTheirDefaults) {
  const TempDir tmp;
  const Scenario s = load_scenario(
      tmp.write("defaults.yaml", render({{8, "  cube: {center: [1.0, 0.0, 0.1], edge: 0.2}"},
                                         {9, std::nullopt},
                                         {10, std::nullopt},
                                         {11, std::nullopt},
                                         {14, "  vy: {sine: {amplitude: 0.08, period: 20.0}}"},
                                         {15, std::nullopt},
                                         {16, std::nullopt}})));
  EXPECT_EQ(s.cube_yaw, 0.0);
  EXPECT_TRUE(s.points.empty());
  EXPECT_TRUE(s.cylinders.empty());
  EXPECT_EQ(s.orbit_vy.phase, 0.0);
  EXPECT_EQ(s.orbit_vy.offset, 0.0);
  EXPECT_EQ(s.orbit_vy.start, 0.0);
  EXPECT_EQ(s.orbit_vy.end, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.orbit_vz.kind, ProfileKind::none);  // absent channel: not driven
  EXPECT_EQ(s.orbit_r_d.kind, ProfileKind::none);
}

TEST(ScenarioBase, CylinderWithoutHeightIsInfinite) {
  const TempDir tmp;
  const Scenario s = load_scenario(
      tmp.write("tall.yaml", render({{11, "    - {cylinder: [0.3, -0.7], radius: 0.1}"}})));
  ASSERT_EQ(s.cylinders.size(), 1u);
  EXPECT_EQ(s.cylinders[0].height, std::numeric_limits<double>::infinity());
}

TEST(ScenarioBase, EmptySectionsMeanNothing) {
  const TempDir tmp;
  const Scenario s = load_scenario(tmp.write("empty.yaml", render({{10, std::nullopt},
                                                                   {11, std::nullopt},
                                                                   {14, std::nullopt},
                                                                   {15, std::nullopt},
                                                                   {16, std::nullopt}})));
  EXPECT_TRUE(s.points.empty());
  EXPECT_TRUE(s.cylinders.empty());
  EXPECT_EQ(s.orbit_vy.kind, ProfileKind::none);
}

TEST(ScenarioBase, RampChannel) {
  const TempDir tmp;
  const Scenario s = load_scenario(tmp.write(
      "ramp.yaml", render({{16, "  vz: {ramp: {from: 0.0, to: 0.1}, start: 1.0, end: 5.0}"}})));
  EXPECT_EQ(s.orbit_vz.kind, ProfileKind::ramp);
  EXPECT_EQ(s.orbit_vz.from, 0.0);
  EXPECT_EQ(s.orbit_vz.to, 0.1);
  EXPECT_NEAR(s.orbit_vz.at(3.0), 0.05, 1e-12);
}

TEST(ScenarioBase, PanChannelsInTheirSlots) {
  const TempDir tmp;
  const Scenario s = load_scenario(
      tmp.write("pan.yaml",
                render({{3, "mode: pan"},
                        {14, "  vx: {constant: 0.1}\n  vy: {constant: 0.2}\n  vz: {constant: 0.3}"},
                        {15, "  wx: {constant: 1.0}\n  wy: {constant: 2.0}"},
                        {16, "  wz: {ramp: {from: -4.0, to: 4.0}, end: 8.0}"}})));
  EXPECT_EQ(s.mode, ScenarioMode::pan);
  EXPECT_EQ(s.pan[kPanVx].value, 0.1);
  EXPECT_EQ(s.pan[kPanVy].value, 0.2);
  EXPECT_EQ(s.pan[kPanVz].value, 0.3);
  EXPECT_EQ(s.pan[kPanWx].value, 1.0);
  EXPECT_EQ(s.pan[kPanWy].value, 2.0);
  EXPECT_EQ(s.pan[kPanWz].kind, ProfileKind::ramp);
  EXPECT_EQ(s.pan[kPanWz].from, -4.0);
  EXPECT_EQ(s.orbit_vy.kind, ProfileKind::none);
  EXPECT_EQ(s.orbit_vz.kind, ProfileKind::none);
  EXPECT_EQ(s.orbit_r_d.kind, ProfileKind::none);
}

TEST(ScenarioBase, ExactlyTenMillionCyclesIsAccepted) {
  const TempDir tmp;
  const Scenario s =
      load_scenario(tmp.write("long.yaml", render({{1, "duration: 40000"}, {16, std::nullopt}})));
  EXPECT_EQ(s.duration, 40000.0);
}

struct Broken {
  const char* name;
  Edits edits;
  const char* expected;  // after "<path>:"
};

// gtest prints a case by its name rather than as a byte dump.
void PrintTo(const Broken& b, std::ostream* os) {
  *os << b.name;
}

class ScenarioBroken : public ::testing::TestWithParam<Broken> {};

TEST_P(ScenarioBroken, RefusedWithExactMessage) {
  const TempDir tmp;
  const std::string path = tmp.write("broken.yaml", render(GetParam().edits));
  EXPECT_EQ(error_of(path), path + ":" + GetParam().expected);
}

const std::string kTooManyTimes =
    "  r_d: {steps: {times: " + seq(33, 0.0, 0.5) + ", values: " + seq(33, 0.3, 0.01) + "}}";
std::string many_cylinders(int n) {
  std::string out;
  for (int i = 0; i < n; ++i)
    out += std::string(i ? "\n" : "") + "    - {cylinder: [" + std::to_string(i) +
           ", 3.0], radius: 0.1}";
  return out;
}
const std::string kSeventeenCylinders = many_cylinders(17);

// clang-format off
INSTANTIATE_TEST_SUITE_P(, ScenarioBroken, ::testing::Values(
  Broken{"MissingDuration", {{1, std::nullopt}}, "1: duration: missing required key"},
  Broken{"MissingSection", {{12, std::nullopt}}, "1: limits: missing required key"},
  Broken{"MissingNestedKey", {{5, "  base: {x: 0.1, theta: 0.3}"}}, "5: robot.base.y: missing required key"},
  Broken{"PeriodNotANumber", {{2, "period: fast"}}, "2: period: expected a number, got 'fast'"},
  Broken{"QuotedNumber", {{1, "duration: \"30\""}}, "1: duration: expected a number, got the quoted string \"30\""},
  Broken{"SectionIsScalar", {{7, "scene: 3"}, {8, std::nullopt}, {9, std::nullopt}, {10, std::nullopt}, {11, std::nullopt}},
         "7: scene: expected a mapping of keys, got '3'"},
  Broken{"UnknownTopKey", {{16, "  vz: {constant: 0.03}\ncolour: red"}}, "17: colour: unknown key"},
  Broken{"UnknownNestedKey", {{8, "  cube: {center: [1.0, 0.0, 0.1], edge: 0.2, roll: 0.1}"}}, "8: scene.cube.roll: unknown key"},
  Broken{"DuplicateKey", {{16, "  vz: {constant: 0.03}\n  vz: {constant: 0.04}"}}, "17: operator.vz: duplicate key"},
  Broken{"NaNDuration", {{1, "duration: .nan"}}, "1: duration: must be a finite number, got '.nan'"},
  Broken{"InfInArm", {{6, "  arm: [2.967, .inf, -1.326, 1.876, 2.923]"}}, "6: robot.arm[1]: must be a finite number, got '.inf'"},
  Broken{"InfEnd", {{16, "  vz: {constant: 0.03, end: .inf}"}}, "16: operator.vz.end: must be a finite number, got '.inf'"},
  Broken{"ArmTooShort", {{6, "  arm: [2.967, 1.833, -1.326, 1.876]"}}, "6: robot.arm: expected 5 numbers, got 4"},
  Broken{"ArmNotASequence", {{6, "  arm: 2.967"}}, "6: robot.arm: expected a sequence of 5 numbers, got '2.967'"},
  Broken{"CubeEdgeZero", {{8, "  cube: {center: [1.0, 0.0, 0.1], edge: 0}"}}, "8: scene.cube.edge: must be in (0, 5], got 0"},
  Broken{"NegativeDuration", {{1, "duration: -1"}}, "1: duration: must be in (0, 86400], got -1"},
  Broken{"RMinNotBelowRMax", {{12, "limits: {z_min: 0.10, r_r: 0.15, r_min: 0.9, r_max: 0.3}"}},
         "12: limits.r_min: must be < limits.r_max (0.9 vs 0.3): the orbit distance range would be empty"},
  Broken{"RMinEqualsRMax", {{12, "limits: {z_min: 0.10, r_r: 0.15, r_min: 0.5, r_max: 0.5}"}},
         "12: limits.r_min: must be < limits.r_max (0.5 vs 0.5): the orbit distance range would be empty"},
  Broken{"UnknownMode", {{3, "mode: circle"}}, "3: mode: expected one of orbit, pan, got 'circle'"},
  Broken{"TooManyCycles", {{2, "period: 0.000001"}},
         "1: duration: must span at most 10000000 cycles of period (1e-06 s), got 30000000"},
  Broken{"JustTooManyCycles", {{1, "duration: 40000.004"}},
         "1: duration: must span at most 10000000 cycles of period (0.004 s), got 10000001"},
  Broken{"StepsTimesNotIncreasing", {{15, "  r_d: {steps: {times: [1.0, 10.0, 10.0], values: [0.5, 0.6, 0.45]}}"}},
         "15: operator.r_d.steps.times[2]: must be > operator.r_d.steps.times[1] (10 vs 10): steps times must increase strictly"},
  Broken{"StepsTimesDecreasing", {{15, "  r_d: {steps: {times: [5.0, 1.0], values: [0.5, 0.6]}}"}},
         "15: operator.r_d.steps.times[1]: must be > operator.r_d.steps.times[0] (1 vs 5): steps times must increase strictly"},
  Broken{"StepsLengthsDiffer", {{15, "  r_d: {steps: {times: [1.0, 10.0, 20.0], values: [0.5, 0.6]}}"}},
         "15: operator.r_d.steps.values: expected as many values as times (3), got 2"},
  Broken{"StepsTooMany", {{15, kTooManyTimes}}, "15: operator.r_d.steps.times: expected 1 to 32 numbers, got 33"},
  Broken{"StepsEmpty", {{15, "  r_d: {steps: {times: [], values: []}}"}}, "15: operator.r_d.steps.times: expected 1 to 32 numbers, got 0"},
  Broken{"StepsBeforeStart", {{15, "  r_d: {steps: {times: [1.0, 10.0], values: [0.5, 0.6]}, start: 2.0}"}},
         "15: operator.r_d.steps.times[0]: must be >= operator.r_d.start (1 vs 2): a step before the channel starts"},
  Broken{"StepsAfterEnd", {{15, "  r_d: {steps: {times: [1.0, 10.0], values: [0.5, 0.6]}, end: 10.0}"}},
         "15: operator.r_d.steps.times[1]: must be < operator.r_d.end (10 vs 10): a step after the channel ends"},
  Broken{"StepsMissingValues", {{15, "  r_d: {steps: {times: [1.0]}}"}}, "15: operator.r_d.steps.values: missing required key"},
  Broken{"StepValueOutOfRange", {{15, "  r_d: {steps: {times: [1.0, 2.0], values: [0.5, 0.0]}}"}},
         "15: operator.r_d.steps.values[1]: must be in (0, 5], got 0"},
  Broken{"RampWithoutEnd", {{16, "  vz: {ramp: {from: 0.0, to: 0.1}, start: 1.0}"}},
         "16: operator.vz.end: missing required key: a ramp needs a finite end"},
  Broken{"RampMissingTo", {{16, "  vz: {ramp: {from: 0.0}, end: 3.0}"}}, "16: operator.vz.ramp.to: missing required key"},
  Broken{"SinePeriodZero", {{14, "  vy: {sine: {amplitude: 0.08, period: 0.0}}"}}, "14: operator.vy.sine.period: must be in (0, 86400], got 0"},
  Broken{"SinePeriodNegative", {{14, "  vy: {sine: {amplitude: 0.08, period: -20.0}}"}}, "14: operator.vy.sine.period: must be in (0, 86400], got -20"},
  Broken{"SineLeavesRange", {{14, "  vy: {sine: {amplitude: 1.5, period: 20.0, offset: 1.0}}"}},
         "14: operator.vy.sine.amplitude: offset ± amplitude must stay in [-2, 2], got [-0.5, 2.5]"},
  Broken{"StartAfterEnd", {{16, "  vz: {constant: 0.03, start: 12.0, end: 2.0}"}},
         "16: operator.vz.end: must be > operator.vz.start (2 vs 12): the channel would never be driven"},
  Broken{"StartEqualsEnd", {{16, "  vz: {constant: 0.03, start: 2.0, end: 2.0}"}},
         "16: operator.vz.end: must be > operator.vz.start (2 vs 2): the channel would never be driven"},
  Broken{"StartAfterRun", {{16, "  vz: {constant: 0.03, start: 30.0}"}},
         "16: operator.vz.start: must be < duration (30 vs 30): the channel would never be driven"},
  Broken{"NegativeStart", {{16, "  vz: {constant: 0.03, start: -1.0}"}}, "16: operator.vz.start: must be in [0, 86400], got -1"},
  Broken{"ConstantOutOfRange", {{16, "  vz: {constant: 3.0}"}}, "16: operator.vz.constant: must be in [-2, 2], got 3"},
  Broken{"NoProfileKind", {{16, "  vz: {start: 2.0}"}}, "16: operator.vz: expected exactly one of constant, steps, sine, ramp"},
  Broken{"TwoProfileKinds", {{16, "  vz: {constant: 0.03, sine: {amplitude: 0.1, period: 2.0}}"}},
         "16: operator.vz.sine: a channel takes exactly one of constant, steps, sine, ramp; operator.vz.constant is already given"},
  Broken{"UnknownChannel", {{16, "  vq: {constant: 0.03}"}}, "16: operator.vq: unknown key"},
  Broken{"PanChannelInOrbit", {{16, "  wx: {constant: 0.1}"}}, "16: operator.wx: is a pan channel, but this scenario's mode is orbit"},
  Broken{"OrbitChannelInPan", {{3, "mode: pan"}}, "15: operator.r_d: is an orbit channel, but this scenario's mode is pan"},
  Broken{"ObstacleNeitherKind", {{10, "    - {radius: 0.1}"}}, "10: scene.obstacles[0]: expected exactly one of point, cylinder"},
  Broken{"ObstacleBothKinds", {{10, "    - {point: [0.5, 0.8], cylinder: [0.5, 0.8]}"}}, "10: scene.obstacles[0]: expected exactly one of point, cylinder"},
  Broken{"PointWithRadius", {{10, "    - {point: [0.5, 0.8], radius: 0.1}"}}, "10: scene.obstacles[0].radius: unknown key"},
  Broken{"CylinderWithoutRadius", {{11, "    - {cylinder: [0.3, -0.7]}"}}, "11: scene.obstacles[1].radius: missing required key"},
  Broken{"CylinderHeightZero", {{11, "    - {cylinder: [0.3, -0.7], radius: 0.1, height: 0}"}},
         "11: scene.obstacles[1].height: must be in (0, 100], got 0"},
  Broken{"PointWrongLength", {{10, "    - {point: [0.5, 0.8, 0.0]}"}}, "10: scene.obstacles[0].point: expected 2 numbers, got 3"},
  Broken{"TooManyCylinders", {{10, std::nullopt}, {11, kSeventeenCylinders}},
         "9: scene.obstacles: at most 16 cylinders (the simulator's capacity), got 17"},
  Broken{"ObstaclesNotASequence", {{9, "  obstacles: {point: [0.5, 0.8]}"}, {10, std::nullopt}, {11, std::nullopt}},
         "9: scene.obstacles: expected a sequence of obstacles, got a mapping"},
  Broken{"YamlSyntax", {{16, "  vz: {constant: 0.03"}}, "17: <document>: YAML syntax error: end of map flow not found"},
  Broken{"EmptyFile", {{1, std::nullopt}, {2, std::nullopt}, {3, std::nullopt}, {4, std::nullopt}, {5, std::nullopt},
                       {6, std::nullopt}, {7, std::nullopt}, {8, std::nullopt}, {9, std::nullopt}, {10, std::nullopt},
                       {11, std::nullopt}, {12, std::nullopt}, {13, std::nullopt}, {14, std::nullopt}, {15, std::nullopt},
                       {16, "# nothing here"}},
         "1: <document>: the file is empty"},
  Broken{"DocumentIsSequence", {{1, "- 1"}, {2, "- 2"}, {3, std::nullopt}, {4, std::nullopt}, {5, std::nullopt},
                       {6, std::nullopt}, {7, std::nullopt}, {8, std::nullopt}, {9, std::nullopt}, {10, std::nullopt},
                       {11, std::nullopt}, {12, std::nullopt}, {13, std::nullopt}, {14, std::nullopt}, {15, std::nullopt},
                       {16, std::nullopt}},
         "1: <document>: expected a mapping of keys, got a sequence"}
), [](const ::testing::TestParamInfo<Broken>& info) { return std::string(info.param.name); });
// clang-format on

TEST(ScenarioFile, MissingFileIsRefused) {
  const TempDir tmp;
  const std::string path = (tmp.path() / "nope.yaml").string();
  EXPECT_EQ(error_of(path),
            path + ":1: <document>: cannot read the file (missing or not a regular file)");
}

TEST(ScenarioFile, DirectoryIsRefused) {
  const TempDir tmp;
  const std::string path = tmp.path().string();
  EXPECT_EQ(error_of(path),
            path + ":1: <document>: cannot read the file (missing or not a regular file)");
}

// ---- the shipped scenarios

fs::path scenario_dir() {
  return fs::path(ORBIT_SOURCE_DIR) / "config" / "scenarios";
}

TEST(ScenarioShipped, EveryFileLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(scenario_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    EXPECT_NO_THROW((void)load_scenario(entry.path().string())) << error_of(entry.path().string());
  }
  EXPECT_GE(count, 7);
}

Scenario shipped(const char* name) {
  return load_scenario((scenario_dir() / name).string());
}

const control::ArmVector kPaperArm =
    (control::ArmVector() << 2.967, 1.833, -1.326, 1.876, 2.923).finished();
const control::ArmVector kCase2Arm =
    (control::ArmVector() << 2.967, 2.2, -1.5, 1.75, 2.923).finished();

TEST(ScenarioShipped, PaperCase1AsSpecified) {
  const Scenario s = shipped("paper_case1.yaml");
  EXPECT_EQ(s.duration, 30.0);
  EXPECT_EQ(s.period, 0.004);
  EXPECT_EQ(s.mode, ScenarioMode::orbit);
  EXPECT_EQ(s.base.x, 0.0);
  EXPECT_EQ(s.base.y, 0.0);
  EXPECT_EQ(s.base.theta, 0.12);
  EXPECT_EQ(s.q, kPaperArm);
  EXPECT_EQ(s.cube_center, Eigen::Vector3d(1.0, 0.0, 0.1));
  EXPECT_EQ(s.cube_edge, 0.2);
  ASSERT_EQ(s.cylinders.size(), 1u);
  EXPECT_EQ(s.cylinders[0].x, -0.1);
  EXPECT_EQ(s.cylinders[0].y, 1.0);
  EXPECT_EQ(s.cylinders[0].radius, 0.1);
  EXPECT_EQ(s.z_min, 0.10);
  EXPECT_EQ(s.r_r, 0.15);
  EXPECT_EQ(s.r_min, 0.3);
  EXPECT_EQ(s.r_max, 0.9);
  // vy: 0.08 m/s sine of period 20 s on [2, 22): peak 5 s after start, one full period.
  EXPECT_EQ(s.orbit_vy.at(1.0), 0.0);
  EXPECT_NEAR(s.orbit_vy.at(7.0), 0.08, 1e-12);
  EXPECT_FALSE(s.orbit_vy.active(22.0));
  EXPECT_EQ(s.orbit_r_d.at(0.0), 0.5);
  EXPECT_EQ(s.orbit_r_d.at(15.0), 0.6);
  EXPECT_EQ(s.orbit_r_d.at(29.0), 0.5);
  EXPECT_EQ(s.orbit_vz.kind, ProfileKind::none);
}

TEST(ScenarioShipped, PaperCase2AsSpecified) {
  const Scenario s = shipped("paper_case2.yaml");
  EXPECT_EQ(s.duration, 24.0);
  EXPECT_EQ(s.q, kCase2Arm);
  ASSERT_EQ(s.cylinders.size(), 1u);
  EXPECT_EQ(s.cylinders[0].y, -0.9);
  EXPECT_FALSE(s.orbit_vz.active(1.0));
  EXPECT_EQ(s.orbit_vz.at(2.0), 0.025);
  EXPECT_EQ(s.orbit_vz.at(9.9), 0.025);
  EXPECT_EQ(s.orbit_vz.at(11.0), 0.0);
  EXPECT_EQ(s.orbit_vz.at(12.0), -0.025);
  EXPECT_EQ(s.orbit_vz.at(19.9), -0.025);
  EXPECT_FALSE(s.orbit_vz.active(20.0));
  EXPECT_EQ(s.orbit_r_d.at(0.0), 0.45);
  EXPECT_EQ(s.orbit_vy.kind, ProfileKind::none);
}

TEST(ScenarioShipped, FullCircleCoversOneCircumference) {
  const Scenario s = shipped("orbit_full_circle.yaml");
  const double arc = s.orbit_vy.value * (s.orbit_vy.end - s.orbit_vy.start);
  EXPECT_NEAR(arc, 2.0 * M_PI * s.orbit_r_d.value, 0.01);  // m, within 1 cm of the circumference
  EXPECT_LT(s.orbit_vy.end, s.duration);
}

TEST(ScenarioShipped, SafetyScenariosPushTheirBound) {
  // floor: more downward travel than the camera can have above z_min (it starts below 1 m).
  const Scenario floor = shipped("safety_floor.yaml");
  EXPECT_LT(floor.orbit_vz.value * (floor.orbit_vz.end - floor.orbit_vz.start), -0.5);
  // obstacle: a cylinder and sideways orbiting.
  const Scenario obstacle = shipped("safety_obstacle.yaml");
  EXPECT_FALSE(obstacle.cylinders.empty());
  EXPECT_NE(obstacle.orbit_vy.kind, ProfileKind::none);
  // joint limit: pan roll of 1 rad/s for 8 s, more than joint 5's range [0, 5.8469].
  const Scenario joint = shipped("safety_joint_limit.yaml");
  EXPECT_EQ(joint.mode, ScenarioMode::pan);
  EXPECT_EQ(joint.pan[kPanWx].value, 1.0);
  EXPECT_EQ(joint.pan[kPanWx].end - joint.pan[kPanWx].start, 8.0);
  // object close: r_d reaches r_min = 0.1, below the config's camera-object minimum 0.15.
  const Scenario close = shipped("safety_object_close.yaml");
  EXPECT_EQ(close.r_min, 0.1);
  const Profile& r_d = close.orbit_r_d;
  EXPECT_EQ(r_d.values[static_cast<std::size_t>(r_d.step_count - 1)], 0.1);
  EXPECT_LT(r_d.at(close.duration - 0.004), 0.15);
}

}  // namespace
}  // namespace orbit::fw
