#include "orbit/control/whole_body_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "orbit/control/brake.hpp"
#include "orbit/control/configuration_check.hpp"
#include "orbit/control/mecanum.hpp"
#include "orbit/control/safety_rows.hpp"

namespace orbit::control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const char* to_string(SafetyKind kind) noexcept {
  switch (kind) {
    case SafetyKind::joint_position:
      return "joint limit";
    case SafetyKind::joint_velocity:
      return "joint speed";
    case SafetyKind::base_velocity:
      return "base speed";
    case SafetyKind::acceleration:
      return "acceleration";
    case SafetyKind::wheel_speed:
      return "wheel speed";
    case SafetyKind::wheel_acceleration:
      return "wheel acceleration";
    case SafetyKind::altitude:
      return "altitude floor";
    case SafetyKind::obstacle:
      return "obstacle";
    case SafetyKind::object_footprint:
      return "object (base)";
    case SafetyKind::object_distance:
      return "object too close";
  }
  return "unknown";
}

WholeBodyController::WholeBodyController(const RobotModel& model,
                                         const ControllerParams& params) noexcept
    : model_(model), params_(params), orbit_(params_), pan_(params_) {
  if (mecanum_model_valid(model.base)) {
    for (int j = 0; j < kBaseDofs; ++j) {
      wheel_map_.col(j) = mecanum_wheel_speeds(model.base, BaseTwist::Unit(j));
    }
  }
  // The base part of the window scaled so that every twist in it keeps each wheel within its
  // acceleration limit: |Δw_i| ≤ σ T Σ_j |M_ij| a_j ≤ a_wheel T. The saturated retry drops the
  // wheel-acceleration rows and relies on this instead.
  saturated_params_ = params_;
  double wheel_rate = 0.0;
  for (int w = 0; w < kWheels; ++w) {
    wheel_rate = std::max(
        wheel_rate, wheel_map_.row(w).cwiseAbs().dot(params_.base_acceleration_limit.cwiseAbs()));
  }
  if (wheel_rate > params_.wheel_acceleration_limit) {
    saturated_params_.base_acceleration_limit *= params_.wheel_acceleration_limit / wheel_rate;
  }
  // The barriers' braking authority is judged on the same wheel-safe box, so a barrier never
  // asks for a deceleration only the axes, not the wheels, could give.
  acceleration_limit_ << params_.arm_acceleration_limit, saturated_params_.base_acceleration_limit;
}

void WholeBodyController::reset(const RobotState& s, const ControlInput& in) noexcept {
  u_prev_.setZero();
  solver_.clear_warm_start();
  compute_kinematic_state(model_, s, ks_);
  if (in.pivot_valid) {
    orbit_.engage(ks_, in.pivot_w);
  }
  last_mode_ = in.mode;
  last_pivot_valid_ = in.pivot_valid;
}

void WholeBodyController::add_safety_row(const RowValue& row, double lower, double upper,
                                         SafetyKind kind, int index) noexcept {
  const int i = problem_.n_in;
  if (i >= kMaxSafetyRows) {
    return;  // capacities are sized so this cannot happen (kMaxSafetyRows is their sum)
  }
  problem_.A.row(i) = row.gradient;
  problem_.lower(i) = lower;
  problem_.upper(i) = upper;
  row_tags_[static_cast<std::size_t>(i)] = {kind, static_cast<std::int16_t>(index), row.value};
  problem_.n_in = i + 1;
}

double WholeBodyController::barrier_rate(const RowValue& row, double bound) const noexcept {
  // ḟ ≥ −k (f − b) (paper eq. 5), and never faster towards the bound than the robot can still
  // brake from: ḟ ≥ −√(2 a h), a the rate at which ḟ can change within the acceleration limits
  // (half of its full authority Σ|g_i| a_i, so that the other rows keep some).
  const double h = row.value - bound;
  if (h <= 0.0) {
    return -params_.k_ie * h;  // beyond the bound: move back out
  }
  const double authority = 0.5 * row.gradient.cwiseAbs().dot(acceleration_limit_);
  return -std::min(params_.k_ie * h, std::sqrt(2.0 * authority * h));
}

void WholeBodyController::saturate_rows_to_window() noexcept {
  // The box is the acceleration window: a row side it cannot reach is moved to the nearest
  // value it can, so the robot pushes back as hard as the drives allow.
  for (int i = 0; i < problem_.n_in; ++i) {
    double reach_hi = 0.0;
    double reach_lo = 0.0;
    for (int j = 0; j < kDofs; ++j) {
      const double g = problem_.A(i, j);
      reach_hi += std::max(g * problem_.lb(j), g * problem_.ub(j));
      reach_lo += std::min(g * problem_.lb(j), g * problem_.ub(j));
    }
    problem_.lower(i) = std::min(problem_.lower(i), reach_hi);
    problem_.upper(i) = std::max(problem_.upper(i), reach_lo);
  }
}

void WholeBodyController::build_safety_rows(const ControlInput& in,
                                            bool wheel_acceleration_rows) noexcept {
  problem_.n_in = 0;
  const double hx = 0.5 * model_.footprint.length;
  const double hy = 0.5 * model_.footprint.width;

  if (mecanum_model_valid(model_.base)) {
    for (int w = 0; w < kWheels; ++w) {
      RowValue row;
      row.gradient.segment<kBaseDofs>(kArmJoints) = wheel_map_.row(w);
      add_safety_row(row, -params_.wheel_speed_limit, params_.wheel_speed_limit,
                     SafetyKind::wheel_speed, w);
    }
    if (wheel_acceleration_rows) {
      const WheelVector w_prev = wheel_map_ * u_prev_.segment<kBaseDofs>(kArmJoints);
      const double dw = params_.wheel_acceleration_limit * params_.period;
      for (int w = 0; w < kWheels; ++w) {
        RowValue row;
        row.gradient.segment<kBaseDofs>(kArmJoints) = wheel_map_.row(w);
        row.value = w_prev(w);
        add_safety_row(row, w_prev(w) - dw, w_prev(w) + dw, SafetyKind::wheel_acceleration, w);
      }
    }
  }

  out_.min_altitude = kInf;
  for (int p = 0; p < params_.altitude_point_count && p < kMaxAltitudePoints; ++p) {
    const RowValue row = point_altitude(ks_, params_.altitude_points[static_cast<std::size_t>(p)]);
    out_.min_altitude = std::min(out_.min_altitude, row.value);
    add_safety_row(row, barrier_rate(row, params_.z_min + params_.bound_margin), kInf,
                   SafetyKind::altitude, p);
  }

  if (in.mode == ControlMode::orbit && in.pivot_valid) {
    const RowValue row = object_distance(ks_, in.pivot_w);
    add_safety_row(row, barrier_rate(row, params_.min_object_distance + params_.bound_margin), kInf,
                   SafetyKind::object_distance, 0);
  }

  out_.min_obstacle_distance = kInf;
  if (in.object_footprint.count >= 3) {
    const RowValue row = base_polygon_distance(ks_.base, hx, hy, in.object_footprint);
    out_.min_obstacle_distance = row.value;
    add_safety_row(row, barrier_rate(row, params_.r_r + params_.bound_margin), kInf,
                   SafetyKind::object_footprint, 0);
  }

  // The nearest kMaxObstacleRows obstacles within range, by insertion into a sorted list.
  const Eigen::Matrix2d R_b_w = Eigen::Rotation2Dd(-ks_.base.theta).toRotationMatrix();
  const Eigen::Vector2d t_w_b(ks_.base.x, ks_.base.y);
  std::array<int, kMaxObstacleRows> nearest{};
  std::array<double, kMaxObstacleRows> nearest_d{};
  int n_nearest = 0;
  const int n_obstacles = std::clamp(in.obstacle_count, 0, kMaxObstacles);
  for (int o = 0; o < n_obstacles; ++o) {
    const CircleObstacle& ob = in.obstacles[static_cast<std::size_t>(o)];
    const Eigen::Vector2d p_b = R_b_w * (ob.p_w - t_w_b);
    const double d = rectangle_signed_distance(hx, hy, p_b).distance - ob.radius;
    out_.min_obstacle_distance = std::min(out_.min_obstacle_distance, d);
    if (d > params_.obstacle_range) {
      continue;
    }
    int pos = std::min(n_nearest, kMaxObstacleRows);
    while (pos > 0 && nearest_d[static_cast<std::size_t>(pos - 1)] > d) {
      if (pos < kMaxObstacleRows) {
        nearest[static_cast<std::size_t>(pos)] = nearest[static_cast<std::size_t>(pos - 1)];
        nearest_d[static_cast<std::size_t>(pos)] = nearest_d[static_cast<std::size_t>(pos - 1)];
      }
      --pos;
    }
    if (pos < kMaxObstacleRows) {
      nearest[static_cast<std::size_t>(pos)] = o;
      nearest_d[static_cast<std::size_t>(pos)] = d;
      n_nearest = std::min(n_nearest + 1, kMaxObstacleRows);
    }
  }
  for (int i = 0; i < n_nearest; ++i) {
    const int o = nearest[static_cast<std::size_t>(i)];
    const CircleObstacle& ob = in.obstacles[static_cast<std::size_t>(o)];
    const RowValue row = base_circle_distance(ks_.base, hx, hy, ob.p_w, ob.radius);
    add_safety_row(row, barrier_rate(row, params_.r_r + params_.bound_margin), kInf,
                   SafetyKind::obstacle, o);
  }
}

void WholeBodyController::build_objective(const RobotState& s) noexcept {
  // ½uᵀHu + fᵀu with H = 2 (Q + Σ w aᵀa), f = −2 (Q u_p + Σ w a t):
  // Σ w (a u − t)² + (u − u_p)ᵀQ(u − u_p) up to a constant, u_p the posture bias (arm only).
  problem_.H.setZero();
  problem_.H.diagonal() = 2.0 * params_.q_weight;
  problem_.f.setZero();
  for (int i = 0; i < kArmJoints; ++i) {
    const ArmJointModel& j = model_.arm.joints[static_cast<std::size_t>(i)];
    const double u_posture = -params_.posture_gain * (s.q(i) - 0.5 * (j.lower + j.upper));
    problem_.f(i) = -2.0 * params_.q_weight(i) * u_posture;
  }
  for (int i = 0; i < tasks_.count; ++i) {
    const double w = tasks_.weight(i);
    problem_.H.noalias() += 2.0 * w * tasks_.A.row(i).transpose() * tasks_.A.row(i);
    problem_.f.noalias() -= 2.0 * w * tasks_.target(i) * tasks_.A.row(i).transpose();
  }
}

bool WholeBodyController::solve(const RobotState& s) noexcept {
  bounds_ = command_bounds(params_, model_.arm, s.q, u_prev_);
  problem_.lb = bounds_.lower;
  problem_.ub = bounds_.upper;
  return solve_prepared();
}

bool WholeBodyController::solve_prepared() noexcept {
  qp::Settings settings;
  settings.max_iterations = params_.max_iterations;
  settings.warm_start = true;
  const auto& r = solver_.solve(problem_, settings);
  out_.status = r.status;
  out_.iterations += r.iterations;
  return r.status == qp::Status::optimal ||
         (r.status == qp::Status::iteration_limit && r.primal_feasible);
}

void WholeBodyController::brake() noexcept {
  out_.u = brake_step(params_, model_.base, u_prev_);
}

void WholeBodyController::report_active(const CommandBounds& bounds) noexcept {
  out_.n_active = 0;
  const auto& r = solver_.result();
  auto push = [this](SafetyKind kind, int index, double value) {
    if (out_.n_active < kMaxActiveReported) {
      out_.active[static_cast<std::size_t>(out_.n_active++)] = {
          kind, static_cast<std::int16_t>(index), value};
    }
  };
  for (int i = 0; i < kDofs; ++i) {
    const auto side = r.bound_active[static_cast<std::size_t>(i)];
    if (side == qp::ActiveSide::inactive) {
      continue;
    }
    const BoundReason reason = side == qp::ActiveSide::lower
                                   ? bounds.lower_reason[static_cast<std::size_t>(i)]
                                   : bounds.upper_reason[static_cast<std::size_t>(i)];
    switch (reason) {
      case BoundReason::position_limit:
        push(SafetyKind::joint_position, i, 0.0);
        break;
      case BoundReason::velocity_limit:
        push(i < kArmJoints ? SafetyKind::joint_velocity : SafetyKind::base_velocity,
             i < kArmJoints ? i : i - kArmJoints, 0.0);
        break;
      case BoundReason::acceleration_limit:
        push(SafetyKind::acceleration, i, 0.0);
        break;
    }
  }
  for (int i = 0; i < problem_.n_in; ++i) {
    if (r.row_active[static_cast<std::size_t>(i)] != qp::ActiveSide::inactive) {
      const RowTag& tag = row_tags_[static_cast<std::size_t>(i)];
      push(tag.kind, tag.index, tag.value);
    }
  }
}

const ControlOutput& WholeBodyController::step(const RobotState& s,
                                               const ControlInput& in) noexcept {
  out_.iterations = 0;
  out_.safety_saturated = false;
  out_.fallback = false;
  compute_kinematic_state(model_, s, ks_);

  tasks_.clear();
  const bool orbiting = in.mode == ControlMode::orbit && in.pivot_valid;
  if (orbiting) {
    if (last_mode_ != ControlMode::orbit || !last_pivot_valid_) {
      orbit_.engage(ks_, in.pivot_w);  // bumpless: r_d starts at the current distance
    }
    orbit_.build_tasks(ks_, in.pivot_w, in.orbit, tasks_);
    out_.orbit = orbit_.errors();
  } else {
    // Pan, or orbit without a pivot: then hold the camera still rather than guess.
    pan_.build_tasks(ks_, in.mode == ControlMode::pan ? in.pan : Twist::Zero(), tasks_);
  }
  last_mode_ = in.mode;
  last_pivot_valid_ = in.pivot_valid;

  build_objective(s);
  build_safety_rows(in, true);
  bool ok = solve(s);
  if (!ok && out_.status == qp::Status::infeasible) {
    // A safety row needs more than the acceleration window gives. The window stays (the drives
    // cannot do more anyway, and a command step would only jerk the robot); its base part
    // shrinks to what every wheel can follow, the wheel-acceleration rows go, and every safety
    // row the window cannot satisfy brakes at the window's limit. If even that conflicts, the
    // caller gets a fallback: the last command braked (DESIGN §5), never the window dropped.
    out_.safety_saturated = true;
    build_safety_rows(in, false);
    bounds_ = command_bounds(saturated_params_, model_.arm, s.q, u_prev_);
    problem_.lb = bounds_.lower;
    problem_.ub = bounds_.upper;
    saturate_rows_to_window();
    ok = solve_prepared();
  }
  if (ok) {
    out_.u = solver_.result().x;
    report_active(bounds_);
  } else {
    out_.fallback = true;
    brake();
    out_.n_active = 0;
  }
  u_prev_ = out_.u;
  out_.camera_twist_e = camera_twist_rows(ks_) * out_.u;
  return out_;
}

}  // namespace orbit::control
