// Parameters of the whole-body orbit/pan controller: gains, weights and limits. Plain data, set
// once at init from config/orbitd.yaml (firmware's loader validates every value).
#pragma once

#include <array>

#include "orbit/control/types.hpp"

namespace orbit::control {

inline constexpr int kMaxAltitudePoints = 4;  // points on arm_link_5 kept above z_min
inline constexpr int kMaxObstacleRows = 16;   // nearest obstacle points/cylinders per cycle

struct ControllerParams {
  double period = 0.004;  // s: control period, for the acceleration window and the dolly
  // Feedback gains of Problem 4.2: task rows (k_e) and safety rows (k_ie), 1/s.
  double k_e = 4.0;
  double k_ie = 2.0;
  // Q: the diagonal weight on u in the objective (arm joints, then vx, vy, wz).
  ControlVector q_weight = ControlVector::Constant(1.0);
  // Posture: the arm part of uᵀQu is taken around qd = −posture_gain (q − q_mid), q_mid the middle
  // of each joint's range, so the redundant motion drifts towards mid-range instead of into a
  // limit (a myopic min-‖u‖ choice otherwise spends the wrist's range first). 0 disables it.
  double posture_gain = 0.5;  // 1/s
  // Task weights (soft rows, weighted least squares in the objective).
  double w_distance = 1000.0;  // f1
  double w_bearing = 1000.0;   // f2 (both rows)
  double w_roll = 1000.0;      // f3
  double w_velocity = 1000.0;  // f6: operator's y/z velocity in {e}
  double w_pan = 1000.0;       // pan: the operator's twist, all six rows
  // Joint position limits as velocity dampers: keep `joint_margin` from each limit, approach it
  // no faster than damper_gain · distance and than the braking speed √(2 a d).
  double joint_margin = 0.05;                                    // rad
  double damper_gain = 2.0;                                      // 1/s
  ArmVector arm_velocity_limit = ArmVector::Constant(1.0);       // rad/s
  ArmVector arm_acceleration_limit = ArmVector::Constant(2.0);   // rad/s²
  BaseTwist base_velocity_limit = BaseTwist(0.8, 0.8, 1.6);      // m/s, m/s, rad/s
  BaseTwist base_acceleration_limit = BaseTwist(1.0, 1.0, 2.0);  // m/s², m/s², rad/s²
  double wheel_speed_limit = 16.21;  // rad/s at the wheel (facts sheet AP4)
  // rad/s² at the wheel (AP11 8.106, less 10 %): the acceleration window is also imposed on the
  // four wheel speeds, since a twist within each axis' limit can still ask more of one wheel.
  double wheel_acceleration_limit = 7.3;
  // Safety bounds. Each distance bound is imposed `bound_margin` inside its nominal value: the
  // drives follow a command with a lag τ (tens of ms), so the robot overshoots a bound it
  // approaches at speed v by about v τ; the margin keeps the measured value on the safe side.
  double bound_margin = 0.005;  // m
  double z_min = 0.10;          // m: lowest allowed altitude of the altitude points
  std::array<Eigen::Vector3d, kMaxAltitudePoints> altitude_points{};  // in arm_link_5
  int altitude_point_count = 0;
  double r_r = 0.15;                  // m: minimum base-obstacle distance
  double obstacle_range = 1.5;        // m: obstacles farther than this from the base get no row
  double min_object_distance = 0.15;  // m: camera to pivot, never closer
  // Orbit distance range for the dolly.
  double r_min = 0.25;
  double r_max = 1.0;
  int max_iterations = 50;  // QP cap per solve
};

}  // namespace orbit::control
