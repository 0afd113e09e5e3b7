// Orbit object (paper Problem 4.3) and pan object: the task rows of each mode. Both write into a
// TaskSet; the WholeBodyController adds the safety rows and solves the QP.
#pragma once

#include "orbit/control/controller_params.hpp"
#include "orbit/control/task_rows.hpp"
#include "orbit/control/task_set.hpp"

namespace orbit::control {

// The operator's orbit input: the camera's sideways (y) and upwards (z) speed in {e}, m/s, and
// the dolly: the rate of change of r_d, m/s (positive moves away from the object).
struct OrbitCommand {
  double vy = 0.0;
  double vz = 0.0;
  double dolly_rate = 0.0;
};

// How far each orbit task is from its goal this cycle.
struct OrbitErrors {
  double r = 0.0;          // current distance camera-pivot, m
  double r_d = 0.0;        // desired distance, m
  double bearing_y = 0.0;  // f2 rows: y, z of the unit bearing in {e}
  double bearing_z = 0.0;
  double view_error = 0.0;  // angle optical axis - line to the pivot, rad
  double roll = 0.0;        // f3
};

class OrbitController {
 public:
  explicit OrbitController(const ControllerParams& params) noexcept : params_(params) {}

  // Starts orbiting at the current distance (clamped to [r_min, r_max]), so entering orbit
  // does not jump the distance task.
  void engage(const KinematicState& ks, const Eigen::Vector3d& pivot_w) noexcept;

  // Advances r_d by the dolly over one period (within [r_min, r_max]) and writes the rows of
  // f1, f2 (two rows), f3 and f6 (two rows).
  void build_tasks(const KinematicState& ks, const Eigen::Vector3d& pivot_w,
                   const OrbitCommand& cmd, TaskSet& tasks) noexcept;

  double r_d() const noexcept { return r_d_; }
  void set_r_d(double r_d) noexcept;
  const OrbitErrors& errors() const noexcept { return errors_; }

 private:
  const ControllerParams& params_;
  double r_d_ = 0.5;
  OrbitErrors errors_;
};

// Pan object: the operator's twist of {e} in {e} (v then ω), robot-centric.
class PanController {
 public:
  explicit PanController(const ControllerParams& params) noexcept : params_(params) {}
  void build_tasks(const KinematicState& ks, const Twist& twist_e, TaskSet& tasks) const noexcept;

 private:
  const ControllerParams& params_;
};

}  // namespace orbit::control
