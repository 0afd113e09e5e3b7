// A scenario: everything a lockstep run of orbitd against the simulator needs — duration and
// period, the mode, the robot's initial state, the scene, the safety limits and the operator's
// input as functions of time. Loaded once at init (load_scenario allocates and throws
// ConfigError "file:line: key.path: what is wrong"); evaluating profiles is allocation-free.
// The file format is documented in config/scenarios/README.md.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "orbit/control/types.hpp"
#include "orbit/fw/config_error.hpp"

namespace orbit::fw {

inline constexpr int kMaxProfileSteps = 32;
// A scenario longer than this many cycles is refused: a typo in duration or period must not turn
// a test into an hours-long run.
inline constexpr std::int64_t kMaxScenarioCycles = 10'000'000;

enum class ProfileKind { none, constant, steps, sine, ramp };

// One operator channel as a function of time t (s, from the start of the run). Outside
// [start, end) the channel is not driven: at() is 0 and active() is false. A NaN t is outside.
struct Profile {
  ProfileKind kind = ProfileKind::none;
  double start = 0.0;
  double end = std::numeric_limits<double>::infinity();
  double value = 0.0;  // constant
  // steps: values[i] on [times[i], times[i+1]) (times strictly increasing, ≥ start; the last one
  // holds until end). Before times[0] the channel is not driven either: at() is 0 and active()
  // is false, so an r_d channel never commands a distance of 0.
  std::array<double, kMaxProfileSteps> times{};
  std::array<double, kMaxProfileSteps> values{};
  int step_count = 0;
  // sine: offset + amplitude · sin(2π (t − start) / period + phase)
  double amplitude = 0.0;
  double period = 1.0;
  double phase = 0.0;
  double offset = 0.0;
  // ramp: from `from` at start to `to` at end (end must be finite), linear.
  double from = 0.0;
  double to = 0.0;

  bool active(double t) const noexcept;
  double at(double t) const noexcept;
};

enum class ScenarioMode { orbit, pan };

struct ScenarioCylinder {
  double x = 0.0, y = 0.0, radius = 0.0;
  double height = std::numeric_limits<double>::infinity();  // optional in the file
};

struct ScenarioPoint {
  double x = 0.0, y = 0.0;
};

// Order of Scenario::pan and the channel names in the file.
enum PanChannel : int { kPanVx = 0, kPanVy, kPanVz, kPanWx, kPanWy, kPanWz };
inline constexpr std::array<std::string_view, 6> kPanChannelNames = {"vx", "vy", "vz",
                                                                     "wx", "wy", "wz"};

// Where the orbit's pivot comes from. known: the cube's centre, which the simulator knows as
// V-REP did for the paper (the paper's cases: their initial view is 16 degrees off the cube, so
// the wrist camera first sees the floor beside it). estimated: the wrist depth estimator's
// surface point, as on the robot.
enum class ScenarioPivot { known, estimated };

struct Scenario {
  std::string source;     // file path, for messages
  double duration = 0.0;  // s, > 0
  double period = 0.0;    // s, > 0, cycle_count(duration, period) ≤ kMaxScenarioCycles
  ScenarioMode mode = ScenarioMode::orbit;
  ScenarioPivot pivot = ScenarioPivot::known;  // optional in the file
  // robot: initial base pose in the world and arm angles (within the URDF limits: checked by the
  // caller against the model, which the loader does not know).
  control::BasePose base;
  control::ArmVector q = control::ArmVector::Zero();
  // scene
  Eigen::Vector3d cube_center = Eigen::Vector3d::Zero();
  double cube_edge = 0.0;                   // m, > 0
  double cube_yaw = 0.0;                    // rad, optional
  std::vector<ScenarioPoint> points;        // at most sim::kMaxPointObstacles
  std::vector<ScenarioCylinder> cylinders;  // at most sim::kMaxCylinders
  // limits: override the config's safety values for this run.
  double z_min = 0.0;  // m
  double r_r = 0.0;    // m, > 0: base footprint to obstacle
  double r_min = 0.0;  // m, 0 < r_min < r_max
  double r_max = 0.0;
  // operator. orbit: vy, vz (m/s, sensor frame {e}), r_d (m, absolute desired distance; when not
  // active the controller keeps its current r_d); pan: vx, vy, vz (m/s), wx, wy, wz (rad/s) in {e},
  // indexed by PanChannel. Channels of the other mode stay ProfileKind::none.
  Profile orbit_vy, orbit_vz, orbit_r_d;
  std::array<Profile, 6> pan{};
};

// Cycles a run of `duration` at `period` takes: ceil(duration / period), computed so that a
// quotient a rounding error above an integer (30 / 0.004 = 7500.000000000001) counts as that
// integer. The loader's kMaxScenarioCycles check and the runner use this one definition.
// Non-finite or non-positive arguments give 0.
std::int64_t cycle_count(double duration, double period) noexcept;

// Reads and validates path. Throws ConfigError("file:line: key.path: what is wrong", 1-based line)
// on the first problem: unreadable file, YAML syntax, missing, unknown or duplicate key, wrong
// type, NaN/Inf, value out of range, inconsistent values, a channel of the other mode.
Scenario load_scenario(const std::string& path);

}  // namespace orbit::fw
