#include "orbit/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "orbit/control/mecanum.hpp"

namespace orbit::sim {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("orbit::sim::Simulator: " + what);
  }
}

bool nonneg_finite(double x) {
  return std::isfinite(x) && x >= 0.0;
}
bool positive(double x) {
  return !std::isnan(x) && x > 0.0;
}  // +inf allowed

void validate(const control::RobotModel& model, const SimConfig& c) {
  for (int j = 0; j < control::kArmJoints; ++j) {
    const auto& jm = model.arm.joints[static_cast<std::size_t>(j)];
    const std::string name = "arm joint " + std::to_string(j + 1) + ": ";
    require(std::isfinite(jm.lower) && std::isfinite(jm.upper) && jm.lower <= jm.upper,
            name + "limits must be finite with lower <= upper");
    require(positive(jm.max_velocity), name + "max_velocity must be > 0");
    require(positive(c.arm_max_acceleration[static_cast<std::size_t>(j)]),
            name + "arm_max_acceleration must be > 0");
    require(!c.quantize_encoders ||
                (std::isfinite(c.arm_encoder_resolution[static_cast<std::size_t>(j)]) &&
                 c.arm_encoder_resolution[static_cast<std::size_t>(j)] > 0.0),
            name + "arm_encoder_resolution must be > 0");
  }
  require(std::isfinite(model.base.wheel_radius) && model.base.wheel_radius > 0.0,
          "base wheel_radius must be > 0");
  require(std::isfinite(model.base.lx + model.base.ly) && model.base.lx + model.base.ly > 0.0,
          "base lx + ly must be > 0");
  require(nonneg_finite(c.arm_lag_tau), "arm_lag_tau must be >= 0");
  require(nonneg_finite(c.wheel_lag_tau), "wheel_lag_tau must be >= 0");
  require(positive(c.wheel_max_velocity), "wheel_max_velocity must be > 0");
  require(positive(c.wheel_max_acceleration), "wheel_max_acceleration must be > 0");
  require(!c.quantize_encoders ||
              (std::isfinite(c.wheel_encoder_resolution) && c.wheel_encoder_resolution > 0.0),
          "wheel_encoder_resolution must be > 0");
  require(nonneg_finite(c.arm_position_noise_std), "arm_position_noise_std must be >= 0");
  require(nonneg_finite(c.odometry_position_noise_std), "odometry_position_noise_std must be >= 0");
  require(nonneg_finite(c.odometry_heading_noise_std), "odometry_heading_noise_std must be >= 0");
  require(c.drive_command_timeout_ns >= 0, "drive_command_timeout_ns must be >= 0");
  require(c.initial_q.allFinite(), "initial_q must be finite");
  require(std::isfinite(c.initial_pose.x) && std::isfinite(c.initial_pose.y) &&
              std::isfinite(c.initial_pose.theta),
          "initial_pose must be finite");
}

double finite_or_zero(double x) noexcept {
  return std::isfinite(x) ? x : 0.0;
}

}  // namespace

double advance_axis(double& v, double cmd, double dt, double tau, double v_max,
                    double a_max) noexcept {
  const double v0 = v;
  double v_new = cmd;
  double dp = cmd * dt;
  if (tau > 0.0) {
    const double a = -std::expm1(-dt / tau);  // 1 - e^{-dt/tau} without cancellation
    v_new = v0 + (cmd - v0) * a;
    dp = cmd * dt - (cmd - v0) * tau * a;
  }
  bool limited = false;
  if (v_new > v_max) {
    v_new = v_max;
    limited = true;
  } else if (v_new < -v_max) {
    v_new = -v_max;
    limited = true;
  }
  const double dv_max = a_max * dt;
  if (v_new - v0 > dv_max) {
    v_new = v0 + dv_max;
    limited = true;
  } else if (v0 - v_new > dv_max) {
    v_new = v0 - dv_max;
    limited = true;
  }
  if (limited) {
    dp = 0.5 * (v0 + v_new) * dt;
  }
  v = v_new;
  return dp;
}

control::BasePose integrate_planar_twist(const control::BasePose& pose,
                                         const control::BaseTwist& twist, double dt) noexcept {
  // Body-frame displacement = (integral_0^dt R(wz t) dt) (vx, vy) = dt [[S, -C], [C, S]] (vx, vy)
  // with S = sin(phi)/phi, C = (1 - cos(phi))/phi, phi = wz dt.
  const double phi = twist.z() * dt;
  double S = 1.0;
  double C = 0.0;
  if (std::abs(phi) < 1e-4) {
    const double phi2 = phi * phi;  // truncation error of both series < 1e-18 relative
    S = 1.0 - phi2 / 6.0 * (1.0 - phi2 / 20.0);
    C = 0.5 * phi * (1.0 - phi2 / 12.0);
  } else {
    const double sh = std::sin(0.5 * phi);
    S = std::sin(phi) / phi;
    C = 2.0 * sh * sh / phi;  // 1 - cos(phi) = 2 sin^2(phi/2), no cancellation
  }
  const double dx_b = dt * (S * twist.x() - C * twist.y());
  const double dy_b = dt * (C * twist.x() + S * twist.y());
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  return control::BasePose{pose.x + c * dx_b - s * dy_b, pose.y + s * dx_b + c * dy_b,
                           pose.theta + phi};
}

Simulator::Simulator(const control::RobotModel& model, const SimConfig& config, const Scene& scene)
    : model_(model), config_(config), scene_(scene), time_ns_(config.start_time_ns) {
  validate(model_, config_);
  set_arm_position(config_.initial_q);
  set_base_pose(config_.initial_pose);
}

void Simulator::step(std::int64_t dt_ns) noexcept {
  if (dt_ns <= 0) {
    return;
  }
  const double dt = static_cast<double>(dt_ns) * 1e-9;
  time_ns_ += dt_ns;

  for (int j = 0; j < control::kArmJoints; ++j) {
    const auto js = static_cast<std::size_t>(j);
    if (frozen_[js]) {
      qd_[j] = 0.0;
      continue;
    }
    const auto& jm = model_.arm.joints[js];
    q_[j] += advance_axis(qd_[j], arm_cmd_[j], dt, config_.arm_lag_tau, jm.max_velocity,
                          config_.arm_max_acceleration[js]);
    // The end stop: the joint stops dead there (the drive's limit monitor would brake earlier;
    // that is the controller's job, and a test must see it fail to do so).
    if (q_[j] > jm.upper) {
      q_[j] = jm.upper;
      qd_[j] = 0.0;
    } else if (q_[j] < jm.lower) {
      q_[j] = jm.lower;
      qd_[j] = 0.0;
    }
  }

  control::WheelVector mean_speed;
  for (int i = 0; i < control::kWheels; ++i) {
    const double dp = advance_axis(wheel_vel_[i], wheel_cmd_[i], dt, config_.wheel_lag_tau,
                                   config_.wheel_max_velocity, config_.wheel_max_acceleration);
    wheel_angle_[i] += dp;
    mean_speed[i] = dp / dt;
  }
  // The base follows the wheels' mean speeds over the step: exact when they are constant.
  pose_ = integrate_planar_twist(pose_, control::mecanum_base_twist(model_.base, mean_speed), dt);
}

void Simulator::set_arm_command(const control::ArmVector& qd) noexcept {
  for (int j = 0; j < control::kArmJoints; ++j) {
    arm_cmd_[j] = finite_or_zero(qd[j]);
  }
}

void Simulator::set_base_command(const control::BaseTwist& twist) noexcept {
  const control::BaseTwist t(finite_or_zero(twist.x()), finite_or_zero(twist.y()),
                             finite_or_zero(twist.z()));
  wheel_cmd_ = control::mecanum_wheel_speeds(model_.base, t);
}

void Simulator::set_wheel_command(const control::WheelVector& w) noexcept {
  for (int i = 0; i < control::kWheels; ++i) {
    wheel_cmd_[i] = finite_or_zero(w[i]);
  }
}

void Simulator::freeze_joint(int joint, bool frozen) noexcept {
  if (joint < 0 || joint >= control::kArmJoints) {
    return;
  }
  frozen_[static_cast<std::size_t>(joint)] = frozen;
  if (frozen) {
    qd_[joint] = 0.0;
  }
}

bool Simulator::joint_frozen(int joint) const noexcept {
  return joint >= 0 && joint < control::kArmJoints && frozen_[static_cast<std::size_t>(joint)];
}

control::BaseTwist Simulator::base_twist() const noexcept {
  return control::mecanum_base_twist(model_.base, wheel_vel_);
}

Eigen::Isometry3d Simulator::base_in_world() const noexcept {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(pose_.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose_.x, pose_.y, model_.base_link_height);
  return T;
}

void Simulator::set_arm_position(const control::ArmVector& q) noexcept {
  for (int j = 0; j < control::kArmJoints; ++j) {
    const auto& jm = model_.arm.joints[static_cast<std::size_t>(j)];
    q_[j] = std::clamp(finite_or_zero(q[j]), jm.lower, jm.upper);
    qd_[j] = 0.0;
  }
}

void Simulator::set_base_pose(const control::BasePose& pose) noexcept {
  pose_ = pose;
  wheel_vel_.setZero();
}

}  // namespace orbit::sim
