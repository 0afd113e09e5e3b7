// The per-cycle controller: the active mode's task rows (soft, in the objective), the safety rows
// and bounds (hard), one QP over u = (qd1..qd5, vx, vy, wz), solved by our own solver.
// Allocation-free and bounded after construction (at most two QP solves per step).
#pragma once

#include <array>
#include <cstdint>

#include "orbit/control/command_bounds.hpp"
#include "orbit/control/footprint_distance.hpp"
#include "orbit/control/orbit_controller.hpp"
#include "orbit/control/qp/solver.hpp"

namespace orbit::control {

enum class ControlMode : std::uint8_t { orbit, pan };

inline constexpr int kMaxObstacles = 64;  // obstacle points/cylinders offered per cycle
inline constexpr int kMaxSafetyRows = kWheels + kMaxAltitudePoints + 1 /*object distance*/ +
                                      1 /*object footprint*/ + kMaxObstacleRows;

// A vertical cylinder on the floor (radius 0: a point, e.g. from the laser scanner).
struct CircleObstacle {
  Eigen::Vector2d p_w = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

struct ControlInput {
  ControlMode mode = ControlMode::orbit;
  OrbitCommand orbit;
  Twist pan = Twist::Zero();                          // pan: twist of {e} in {e}
  Eigen::Vector3d pivot_w = Eigen::Vector3d::Zero();  // orbit pivot (object point), world
  bool pivot_valid = false;  // without a pivot, orbit holds still (tasks: zero camera twist)
  std::array<CircleObstacle, kMaxObstacles> obstacles{};
  int obstacle_count = 0;
  ConvexPolygon object_footprint;  // the object as an obstacle for the base (count 0: none)
};

// What limited the motion: one entry per active safety row or bound side.
enum class SafetyKind : std::uint8_t {
  joint_position,      // index: joint 0..4
  joint_velocity,      // index: joint
  base_velocity,       // index: 0 vx, 1 vy, 2 wz
  acceleration,        // index: variable 0..7
  wheel_speed,         // index: wheel 0..3 (LF, RF, LB, RB)
  wheel_acceleration,  // index: wheel 0..3
  altitude,            // index: altitude point
  obstacle,            // index: into ControlInput::obstacles
  object_footprint,    // the base against the object
  object_distance,     // the camera too close to the pivot
};

struct ActiveSafety {
  SafetyKind kind = SafetyKind::joint_position;
  std::int16_t index = 0;
  double value = 0.0;  // the row's f (distance, altitude, angle) when it has one
};

inline constexpr int kMaxActiveReported = 16;

struct ControlOutput {
  ControlVector u = ControlVector::Zero();
  qp::Status status = qp::Status::optimal;
  int iterations = 0;
  bool safety_saturated =
      false;              // a safety row was out of the window's reach: it brakes at the limit
  bool fallback = false;  // no solution: u brakes from the last command
  OrbitErrors orbit;      // orbit mode's task errors
  Twist camera_twist_e = Twist::Zero();  // achieved twist of {e} in {e} for u
  double min_obstacle_distance = 0.0;    // smallest base-obstacle distance this cycle (inf: none)
  double min_altitude = 0.0;             // lowest altitude point
  std::array<ActiveSafety, kMaxActiveReported> active{};
  int n_active = 0;
};

// Short operator-facing name of a safety kind ("joint limit", "altitude floor", …).
const char* to_string(SafetyKind kind) noexcept;

class WholeBodyController {
 public:
  WholeBodyController(const RobotModel& model, const ControllerParams& params) noexcept;
  WholeBodyController(const WholeBodyController&) = delete;
  WholeBodyController& operator=(const WholeBodyController&) = delete;

  // Forget the previous command (the robot is at rest) and engage orbit at the current distance.
  void reset(const RobotState& s, const ControlInput& in) noexcept;

  const ControlOutput& step(const RobotState& s, const ControlInput& in) noexcept;

  // The command actually sent when a supervisor overrode step()'s: the next step's acceleration
  // window is taken around it, so handing control back is bumpless.
  void set_applied_command(const ControlVector& u) noexcept { u_prev_ = u; }

  const ControlOutput& step_output() const noexcept { return out_; }
  const KinematicState& kinematics() const noexcept { return ks_; }
  OrbitController& orbit() noexcept { return orbit_; }
  const ControllerParams& params() const noexcept { return params_; }

 private:
  using Qp = qp::Problem<kDofs, 0, kMaxSafetyRows>;
  struct RowTag {
    SafetyKind kind;
    std::int16_t index;
    double value;
  };

  double barrier_rate(const RowValue& row, double bound) const noexcept;
  void saturate_rows_to_window() noexcept;
  void add_safety_row(const RowValue& row, double lower, double upper, SafetyKind kind,
                      int index) noexcept;
  void build_safety_rows(const ControlInput& in, bool wheel_acceleration_rows) noexcept;
  void build_objective(const RobotState& s) noexcept;
  bool solve(const RobotState& s) noexcept;  // with the acceleration window
  bool solve_prepared() noexcept;
  void report_active(const CommandBounds& bounds) noexcept;
  void brake() noexcept;

  const RobotModel& model_;
  const ControllerParams params_;
  OrbitController orbit_;
  PanController pan_;
  ControlMode last_mode_ = ControlMode::orbit;
  bool last_pivot_valid_ = false;
  KinematicState ks_;
  TaskSet tasks_;
  Qp problem_;
  qp::Solver<kDofs, 0, kMaxSafetyRows> solver_;
  std::array<RowTag, kMaxSafetyRows> row_tags_{};
  CommandBounds bounds_;
  ControllerParams saturated_params_;  // params_ with the base window wheel-safe (constructor)
  Eigen::Matrix<double, kWheels, kBaseDofs> wheel_map_ =
      Eigen::Matrix<double, kWheels, kBaseDofs>::Zero();
  ControlVector u_prev_ = ControlVector::Zero();
  ControlVector acceleration_limit_ = ControlVector::Zero();
  ControlOutput out_;
};

}  // namespace orbit::control
