// config/orbitd.yaml loads with its documented values, and broken files are refused with the
// exact "file:line: key.path: what is wrong" message. The broken files are mutations of a compact
// base file defined here (so line numbers are fixed by this test, not by the shipped file).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "orbit/fw/config.hpp"

namespace orbit::fw {
namespace {

namespace fs = std::filesystem;

// Line numbers (1-based) are referred to by the broken cases below.
const std::vector<std::string> kBase = {
    /* 1 */ "robot:",
    /* 2 */ "  urdf: robot.urdf",
    /* 3 */ "  mecanum:",
    /* 4 */ "    wheel_radius: 0.0475",
    /* 5 */ "    lx: 0.235",
    /* 6 */ "    ly: 0.15",
    /* 7 */ "  base_max_velocity: {vx: 0.8, vy: 0.8, wz: 1.6}",
    /* 8 */ "  base_max_acceleration: {vx: 0.35, vy: 0.35, wz: 0.9}",
    /* 9 */ "  arm_max_acceleration: [1.343, 1.343, 2.094, 2.950, 2.950]",
    /* 10 */ "  arm_velocity_scale: 0.5",
    /* 11 */ "loop:",
    /* 12 */ "  period: 0.004",
    /* 13 */ "  rt_priority: 80",
    /* 14 */ "  cpu: 1",
    /* 15 */ "  overrun_fault_count: 5",
    /* 16 */ "control:",
    /* 17 */ "  k_e: 2.0",
    /* 18 */ "  k_ie: 3.0",
    /* 19 */ "  q_diagonal: [1, 1, 1, 1, 1, 4, 4, 2]",
    /* 20 */ "  qp_max_iterations: 100",
    /* 21 */
    "  task_weights: {distance: 100, centering: 90, roll: 50, operator_motion: 10, pan: 11}",
    /* 22 */ "safety:",
    /* 23 */ "  z_min: 0.05",
    /* 24 */ "  r_r: 0.45",
    /* 25 */ "  r_min: 0.25",
    /* 26 */ "  r_max: 1.0",
    /* 27 */ "  sensor_object_min_distance: 0.15",
    /* 28 */ "  joint_limit_margin: 0.05",
    /* 29 */ "  damper_gain: 1.0",
    /* 30 */ "timeouts:",
    /* 31 */ "  operator_command: 0.25",
    /* 32 */ "  range_sensor_stale: 0.3",
    /* 33 */ "  object_lost: 1.0",
    /* 34 */ "  drive_missed_cycles: 5",
    /* 35 */ "sensors:",
    /* 36 */ "  wrist_depth: {range_min: 0.1, range_max: 2.0}",
    /* 37 */ "  scanner: {range_min: 0.02, range_max: 5.6}",
    /* 38 */ "sim:",
    /* 39 */ "  joint_lag: 0.03",
    /* 40 */ "  base_lag: 0.05",
    /* 41 */ "  seed: 7",
    /* 42 */ "  quantization: true",
};

// Line n (1-based) replaced by text (which may hold several lines, or be nullopt to delete it).
using Edits = std::map<int, std::optional<std::string>>;

std::string render(const Edits& edits) {
  std::string out;
  for (int n = 1; n <= static_cast<int>(kBase.size()); ++n) {
    const auto it = edits.find(n);
    if (it == edits.end()) {
      out += kBase[n - 1] + "\n";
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
           ("orbit_config_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "robot.urdf")
        << "<robot name=\"stand-in\"/>\n";  // only its existence matters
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
    (void)load_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConfigShipped, LoadsWithDocumentedValues) {
  const std::string path = std::string(ORBIT_SOURCE_DIR) + "/config/orbitd.yaml";
  const OrbitdConfig c = load_config(path);
  EXPECT_EQ(c.source, path);
  EXPECT_EQ(c.robot.urdf,
            (fs::path(ORBIT_SOURCE_DIR) / "config" / "youbot.urdf").lexically_normal().string());
  // youbot_driver (facts §2)
  EXPECT_EQ(c.robot.mecanum.wheel_radius, 0.0475);
  EXPECT_EQ(c.robot.mecanum.lx, 0.235);
  EXPECT_EQ(c.robot.mecanum.ly, 0.15);
  // LUH base limits
  EXPECT_EQ(c.robot.base_max_velocity.vx, 0.8);
  EXPECT_EQ(c.robot.base_max_velocity.vy, 0.8);
  EXPECT_EQ(c.robot.base_max_velocity.wz, 1.6);
  EXPECT_EQ(c.robot.base_max_acceleration.vx, 0.35);
  EXPECT_EQ(c.robot.base_max_acceleration.wz, 0.9);
  // AP11 (facts §1)
  const std::array<double, 5> ap11 = {1.343, 1.343, 2.094, 2.950, 2.950};
  EXPECT_EQ(c.robot.arm_max_acceleration, ap11);
  EXPECT_EQ(c.robot.arm_velocity_scale, 0.5);
  EXPECT_EQ(c.loop.period, 0.004);
  EXPECT_EQ(c.loop.rt_priority, 80);
  EXPECT_EQ(c.loop.cpu, 1);
  EXPECT_EQ(c.loop.overrun_fault_count, 5);
  EXPECT_EQ(c.control.k_e, 2.0);
  EXPECT_EQ(c.control.k_ie, 2.0);
  const std::array<double, 8> q = {1, 1, 1, 1, 1, 4, 4, 2};
  EXPECT_EQ(c.control.q_diagonal, q);
  EXPECT_EQ(c.control.qp_max_iterations, 100);
  EXPECT_EQ(c.control.task_weights.distance, 10000.0);
  EXPECT_EQ(c.control.task_weights.pan, 10000.0);
  EXPECT_EQ(c.safety.z_min, 0.05);
  EXPECT_EQ(c.safety.r_r, 0.15);
  EXPECT_EQ(c.safety.r_min, 0.25);
  EXPECT_EQ(c.safety.r_max, 1.0);
  EXPECT_EQ(c.safety.sensor_object_min_distance, 0.15);
  EXPECT_EQ(c.safety.joint_limit_margin, 0.05);
  EXPECT_EQ(c.safety.damper_gain, 1.0);
  EXPECT_EQ(c.timeouts.operator_command, 0.25);
  EXPECT_EQ(c.timeouts.range_sensor_stale, 0.3);
  EXPECT_EQ(c.timeouts.object_lost, 1.0);
  EXPECT_EQ(c.timeouts.drive_missed_cycles, 5);
  EXPECT_EQ(c.sensors.wrist_depth.range_min, 0.1);
  EXPECT_EQ(c.sensors.wrist_depth.range_max, 2.0);
  EXPECT_EQ(c.sensors.scanner.range_min, 0.02);
  EXPECT_EQ(c.sensors.scanner.range_max, 5.6);
  EXPECT_EQ(c.sim.joint_lag, 0.020);
  EXPECT_EQ(c.sim.base_lag, 0.05);
  EXPECT_EQ(c.sim.joint_position_noise_std, 0.0);
  EXPECT_EQ(c.sim.range_noise_std, 0.0);
  EXPECT_EQ(c.sim.odometry_position_noise_std, 0.0);
  EXPECT_EQ(c.sim.odometry_heading_noise_std, 0.0);
  EXPECT_EQ(c.sim.seed, 1u);
  EXPECT_FALSE(c.sim.quantization);
}

TEST(ConfigBase, LoadsEveryValueIntoItsField) {
  const TempDir tmp;
  const OrbitdConfig c = load_config(tmp.write("base.yaml", render({})));
  EXPECT_EQ(c.robot.urdf, (tmp.path() / "robot.urdf").string());
  EXPECT_EQ(c.robot.base_max_acceleration.vy, 0.35);
  EXPECT_EQ(c.robot.arm_max_acceleration[2], 2.094);
  EXPECT_EQ(c.control.k_ie, 3.0);
  EXPECT_EQ(c.control.q_diagonal[7], 2.0);
  EXPECT_EQ(c.control.task_weights.centering, 90.0);
  EXPECT_EQ(c.control.task_weights.roll, 50.0);
  EXPECT_EQ(c.control.task_weights.operator_motion, 10.0);
  EXPECT_EQ(c.control.task_weights.pan, 11.0);
  EXPECT_EQ(c.sim.joint_lag, 0.03);
  EXPECT_EQ(c.sim.seed, 7u);
  EXPECT_TRUE(c.sim.quantization);
}

TEST(ConfigBase, OptionalKeysTakeTheirDocumentedDefaults) {
  const TempDir tmp;
  const OrbitdConfig c = load_config(tmp.write(
      "defaults.yaml",
      render({{12, std::nullopt}, {39, std::nullopt}, {41, std::nullopt}, {42, std::nullopt}})));
  EXPECT_EQ(c.loop.period, 0.004);
  EXPECT_EQ(c.sim.joint_lag, 0.020);
  EXPECT_EQ(c.sim.seed, 1u);
  EXPECT_FALSE(c.sim.quantization);
  EXPECT_EQ(c.sim.joint_position_noise_std, 0.0);
}

TEST(ConfigBase, AbsoluteUrdfPathIsKept) {
  const TempDir tmp;
  const std::string urdf = (tmp.path() / "robot.urdf").string();
  const OrbitdConfig c = load_config(tmp.write("abs.yaml", render({{2, "  urdf: " + urdf}})));
  EXPECT_EQ(c.robot.urdf, urdf);
}

struct BrokenCase {
  const char* name;
  Edits edits;
  std::string expected;  // after "<file>:"
};

// clang-format off
const std::vector<BrokenCase> kBroken = {
  {"MissingKey", {{13, std::nullopt}}, "11: loop.rt_priority: missing required key"},
  {"MissingSection", {{30, std::nullopt}, {31, std::nullopt}, {32, std::nullopt}, {33, std::nullopt}, {34, std::nullopt}},
   "1: timeouts: missing required section"},
  {"WrongTypeIntegerGotReal", {{13, "  rt_priority: 80.5"}}, "13: loop.rt_priority: expected an integer, got '80.5'"},
  {"WrongTypeMappingForNumber", {{17, "  k_e: {value: 2}"}}, "17: control.k_e: expected a number, got a mapping"},
  {"QuotedNumber", {{12, "  period: \"0.004\""}}, "12: loop.period: expected a number, got the quoted string \"0.004\""},
  {"NegativePeriod", {{12, "  period: -0.004"}}, "12: loop.period: must be in (0, 0.1], got -0.004"},
  {"NaN", {{17, "  k_e: .nan"}}, "17: control.k_e: must be a finite number, got '.nan'"},
  {"Inf", {{26, "  r_max: .inf"}}, "26: safety.r_max: must be a finite number, got '.inf'"},
  {"NegativeInfInList", {{9, "  arm_max_acceleration: [1.343, -.inf, 2.094, 2.950, 2.950]"}},
   "9: robot.arm_max_acceleration[1]: must be a finite number, got '-.inf'"},
  {"UnknownKey", {{14, "  cpu: 1\n  cpus: 2"}}, "15: loop.cpus: unknown key"},
  {"UnknownSection", {{42, "  quantization: true\nextras:\n  a: 1"}}, "43: extras: unknown key"},
  {"DuplicateKey", {{14, "  cpu: 1\n  cpu: 2"}}, "15: loop.cpu: duplicate key"},
  {"LimitsInverted", {{36, "  wrist_depth: {range_min: 2.5, range_max: 2.0}"}},
   "36: sensors.wrist_depth.range_min: must be < sensors.wrist_depth.range_max (2.5 vs 2): the sensor range would be empty"},
  {"RMinAboveRMax", {{25, "  r_min: 1.5"}},
   "25: safety.r_min: must be < safety.r_max (1.5 vs 1): the orbit distance range would be empty"},
  {"CameraFloorAboveRMin", {{27, "  sensor_object_min_distance: 0.3"}},
   "27: safety.sensor_object_min_distance: must be <= safety.r_min (0.3 vs 0.25): the closest allowed orbit would violate the camera-object floor"},
  {"TimeoutShorterThanPeriod", {{31, "  operator_command: 0.001"}},
   "31: timeouts.operator_command: must be > loop.period (0.001 vs 0.004): a timeout must span more than one cycle"},
  {"PriorityOutOfRange", {{13, "  rt_priority: 120"}}, "13: loop.rt_priority: must be in [1, 99], got 120"},
  {"PriorityZero", {{13, "  rt_priority: 0"}}, "13: loop.rt_priority: must be in [1, 99], got 0"},
  {"VelocityScaleAboveOne", {{10, "  arm_velocity_scale: 1.2"}}, "10: robot.arm_velocity_scale: must be in (0, 1], got 1.2"},
  {"WrongQLength", {{19, "  q_diagonal: [1, 1, 1, 1, 1, 4, 4]"}}, "19: control.q_diagonal: expected 8 numbers, got 7"},
  {"QNotASequence", {{19, "  q_diagonal: 1.0"}}, "19: control.q_diagonal: expected a sequence of 8 numbers, got '1.0'"},
  {"QEntryZero", {{19, "  q_diagonal: [1, 1, 1, 1, 0, 4, 4, 2]"}}, "19: control.q_diagonal[4]: must be in (0, 1e+06], got 0"},
  {"QEntryOnItsOwnLine", {{19, "  q_diagonal:\n    - 1\n    - 1\n    - 1\n    - x\n    - 1\n    - 4\n    - 4\n    - 2"}},
   "23: control.q_diagonal[3]: expected a number, got 'x'"},
  {"NonNumericString", {{24, "  r_r: far"}}, "24: safety.r_r: expected a number, got 'far'"},
  {"EmptyValue", {{24, "  r_r:"}}, "24: safety.r_r: expected a number, got no value"},
  {"NotABool", {{42, "  quantization: yes"}}, "42: sim.quantization: expected true or false, got 'yes'"},
  {"SectionIsScalar", {{35, "sensors: 3"}, {36, std::nullopt}, {37, std::nullopt}},
   "35: sensors: expected a mapping of keys, got '3'"},
  {"MissingUrdfFile", {{2, "  urdf: nowhere.urdf"}}, "2: robot.urdf: file not found: @DIR@/nowhere.urdf"},
};
// clang-format on

// gtest prints the case by name instead of dumping its bytes.
void PrintTo(const BrokenCase& c, std::ostream* os) {
  *os << c.name;
}

class ConfigBroken : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(ConfigBroken, IsRefusedWithFileLineKeyAndReason) {
  const TempDir tmp;
  const std::string path = tmp.write("broken.yaml", render(GetParam().edits));
  std::string expected = path + ":" + GetParam().expected;
  if (const auto at = expected.find("@DIR@"); at != std::string::npos)
    expected.replace(at, 5, tmp.path().string());
  EXPECT_EQ(error_of(path), expected);
}

INSTANTIATE_TEST_SUITE_P(Table, ConfigBroken, ::testing::ValuesIn(kBroken),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ConfigDocument, EmptyFileIsRefused) {
  const TempDir tmp;
  const std::string path = tmp.write("empty.yaml", "");
  EXPECT_EQ(error_of(path), path + ":1: <document>: the file is empty");
}

TEST(ConfigDocument, CommentOnlyFileIsRefusedAsEmpty) {
  const TempDir tmp;
  const std::string path = tmp.write("comments.yaml", "# nothing here\n\n");
  EXPECT_EQ(error_of(path), path + ":1: <document>: the file is empty");
}

TEST(ConfigDocument, MalformedYamlIsRefusedWithTheParserLine) {
  const TempDir tmp;
  // An unclosed flow mapping on line 7.
  const std::string path =
      tmp.write("syntax.yaml", render({{7, "  base_max_velocity: {vx: 0.8, vy: 0.8, wz: 1.6"}}));
  const std::string msg = error_of(path);
  const std::string prefix = path + ":";
  ASSERT_EQ(msg.rfind(prefix, 0), 0u) << msg;
  EXPECT_EQ(msg.substr(prefix.size()),
            "8: <document>: YAML syntax error: end of map flow not found");
}

TEST(ConfigDocument, BadIndentationIsRefused) {
  const TempDir tmp;
  const std::string path = tmp.write("indent.yaml", render({{13, "   rt_priority: 80"}}));
  EXPECT_EQ(error_of(path), path + ":13: <document>: YAML syntax error: illegal map value");
}

TEST(ConfigDocument, TopLevelSequenceIsRefused) {
  const TempDir tmp;
  const std::string path = tmp.write("seq.yaml", "- robot\n- loop\n");
  EXPECT_EQ(error_of(path),
            path + ":1: <document>: expected a mapping of sections, got a sequence");
}

TEST(ConfigDocument, MissingConfigFileIsRefused) {
  const TempDir tmp;
  const std::string path = (tmp.path() / "absent.yaml").string();
  EXPECT_EQ(error_of(path),
            path + ":1: <document>: cannot read the file (missing or not a regular file)");
}

TEST(ConfigDocument, EveryBaseLineIsNeeded) {
  // Deleting any single required leaf line must be refused: guards against a schema key that is
  // silently defaulted. Lines 12, 39, 41, 42 are the optional keys in the base.
  const TempDir tmp;
  for (int n = 1; n <= static_cast<int>(kBase.size()); ++n) {
    if (n == 12 || n == 39 || n == 41 || n == 42) continue;
    const std::string path =
        tmp.write("minus_" + std::to_string(n) + ".yaml", render({{n, std::nullopt}}));
    EXPECT_NE(error_of(path), "(no error)")
        << "line " << n << " (" << kBase[n - 1] << ") is not required";
  }
}

}  // namespace
}  // namespace orbit::fw
