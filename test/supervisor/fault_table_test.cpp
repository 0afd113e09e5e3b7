// DESIGN §5, row by row: each event is injected through the simulator (or the operator link)
// while the real Cycle runs in lockstep on config/scenarios/orbit_full_circle.yaml, and the
// reaction is judged from the cycle records and the simulator's true state.
//
// The event starts at t = 4 s: the operator has asked for 0.12 m/s sideways since t = 1 s, so the
// base and the arm are moving (checked first, see expect_moving), and a stop that steps the
// velocity would show.
//
// Tolerances used throughout:
//  - kWindowTol = 1e-9 (rad/s or m/s) on the acceleration window a·T: the window itself is
//    1.4e-3 m/s (base) to 1.2e-2 rad/s (wrist joints) per cycle; brake_step scales exactly (a few
//    ulp), and the QP holds its bounds to primal_tolerance 1e-11 (1 + |b|). 1e-9 is far above
//    both and far below any real step.
//  - kParallelTol = 1e-12 relative: braking scales u by s in [0, 1), so u_k - s u_{k-1} is
//    rounding only.
//
// Config invalid (the last row) is refused at start by load_config: see
// test/firmware/config_test.cpp (ConfigBroken.IsRefusedWithFileLineKeyAndReason and the
// ConfigDocument tests). Overruns, SIGINT/SIGTERM and the RT loop are tested with the loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "orbit/control/footprint_distance.hpp"
#include "orbit/control/mecanum.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/controller_setup.hpp"
#include "orbit/fw/cycle.hpp"
#include "orbit/fw/operator_input.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/fw/supervisor.hpp"
#include "orbit/hal/status.hpp"

namespace orbit::fw {
namespace {

using control::ControlVector;

constexpr double kWindowTol = 1e-9;
constexpr double kParallelTol = 1e-12;
constexpr std::int64_t kEventCycle = 1000;  // t = 4 s at the scenario's 4 ms period

// ---- the operator link, with the faults a test injects -------------------------------------

// Wraps the scenario's profiles (attached once the rig exists). pass: the profiles; frozen: the
// last command repeated with its old stamp, as a mailbox does when the link goes silent;
// released: the deadman is let go (fresh stamps, engaged = false). A reset request is sent once,
// on the next read, with the engaged flag given.
class InjectedOperator final : public OperatorSource {
 public:
  void attach(OperatorSource& inner) { inner_ = &inner; }
  void pass() { mode_ = Mode::pass; }
  void freeze() { mode_ = Mode::frozen; }
  void release() { mode_ = Mode::released; }
  void request_reset(bool engaged) {
    reset_pending_ = true;
    reset_engaged_ = engaged;
  }
  std::int64_t last_stamp_ns() const { return last_.stamp_ns; }

  OperatorInput read(std::int64_t now_ns) noexcept override {
    OperatorInput in = inner_ != nullptr ? inner_->read(now_ns) : OperatorInput{};
    switch (mode_) {
      case Mode::pass:
        last_ = in;
        break;
      case Mode::frozen:
        in = last_;
        break;
      case Mode::released:
        in.engaged = false;
        last_ = in;
        break;
    }
    if (reset_pending_) {
      reset_pending_ = false;
      in.reset_faults = true;
      in.engaged = reset_engaged_;
    }
    return in;
  }

 private:
  enum class Mode { pass, frozen, released };
  OperatorSource* inner_ = nullptr;
  Mode mode_ = Mode::pass;
  OperatorInput last_;
  bool reset_pending_ = false;
  bool reset_engaged_ = false;
};

// ---- what each cycle did -----------------------------------------------------------------

struct Sample {
  std::int64_t k = 0;
  std::int64_t t_ns = 0;
  SupervisorState state = SupervisorState::boot;
  std::uint32_t stop_reasons = 0;
  std::uint32_t fault_causes = 0;
  std::uint32_t drive_faults = 0;
  ControlVector u = ControlVector::Zero();
  control::ControlOutput control;
  SupervisorCounters counters;
  control::ArmVector q_measured = control::ArmVector::Zero();
  double camera_altitude = 0.0;
  int obstacle_count = 0;
  Eigen::Vector3d pivot_w = Eigen::Vector3d::Zero();
  bool object_lost = false;
  control::ArmVector true_qd = control::ArmVector::Zero();
  control::WheelVector true_wheel_velocity = control::WheelVector::Zero();
};

const char* name(SupervisorState s) {
  return to_string(s);
}

struct Env {
  OrbitdConfig cfg;
  control::RobotModel model;
  Scenario scenario;   // orbit_full_circle: the fault rows
  Scenario floor;      // safety_floor: the operator drives the camera onto the altitude floor
  Scenario estimated;  // estimated_pivot: the pivot from the wrist depth estimator
};

const Env& env() {
  static const Env e = [] {
    const std::string dir = ORBIT_SOURCE_DIR;
    Env x;
    x.cfg = load_config(dir + "/config/orbitd.yaml");
    x.model = robot_model_from_config(x.cfg);
    x.scenario = load_scenario(dir + "/config/scenarios/orbit_full_circle.yaml");
    x.floor = load_scenario(dir + "/config/scenarios/safety_floor.yaml");
    x.estimated = load_scenario(dir + "/config/scenarios/estimated_pivot.yaml");
    return x;
  }();
  return e;
}

// The rig, the injected operator and the log of every cycle run so far (log[k] is cycle k).
class RigRun {
 public:
  explicit RigRun(const OrbitdConfig& cfg = env().cfg, const Scenario& scenario = env().scenario)
      : rig_(std::make_unique<LockstepRig>(cfg, env().model, scenario, &op_)) {
    op_.attach(rig_->scenario_operator());
    log_.reserve(static_cast<std::size_t>(rig_->cycles()) + 4096);  // references stay valid
  }
  LockstepRig& rig() { return *rig_; }
  const LockstepRig& rig() const { return *rig_; }
  InjectedOperator& op() { return op_; }
  const std::vector<Sample>& log() const { return log_; }
  const Sample& at(std::int64_t k) const { return log_.at(static_cast<std::size_t>(k)); }
  const Sample& last() const { return log_.back(); }
  std::int64_t next_cycle() const { return static_cast<std::int64_t>(log_.size()); }
  double period() const { return rig_->params().period; }
  std::int64_t period_ns() const { return std::llround(period() * 1e9); }

  // Runs cycles until (excluding) k_end.
  void run_until(std::int64_t k_end) {
    for (std::int64_t k = next_cycle(); k < k_end; ++k) {
      rig_->step(k);
      log_.push_back(snapshot(k));
    }
  }
  void run_for(std::int64_t cycles) { run_until(next_cycle() + cycles); }
  const Sample& step() {
    run_for(1);
    return last();
  }

 private:
  Sample snapshot(std::int64_t k) const {
    const CycleRecord& r = rig_->record();
    Sample s;
    s.k = k;
    s.t_ns = r.t_ns;
    s.state = r.supervisor_state;
    s.stop_reasons = r.stop_reasons;
    s.fault_causes = r.fault_causes;
    s.drive_faults = r.drive_faults;
    s.u = r.u;
    s.control = r.control;
    s.counters = r.counters;
    s.q_measured = r.state.q;
    s.camera_altitude = r.camera_altitude;
    s.obstacle_count = r.obstacle_count;
    s.pivot_w = r.pivot_w;
    s.object_lost = r.object_lost;
    s.true_qd = rig_->simulator().qd();
    s.true_wheel_velocity = rig_->simulator().wheel_velocity();
    return s;
  }

  InjectedOperator op_;
  std::unique_ptr<LockstepRig> rig_;
  std::vector<Sample> log_;
};

// ---- independent references ------------------------------------------------------------------

double axis_acceleration(const control::ControllerParams& p, int i) {
  return i < control::kArmJoints ? p.arm_acceleration_limit(i)
                                 : p.base_acceleration_limit(i - control::kArmJoints);
}

// |u - u_prev| ≤ a·T on every axis and on every wheel (the mecanum map is linear, so a wheel's
// speed change is the map of the twist change).
::testing::AssertionResult within_window(const control::ControllerParams& p,
                                         const ControlVector& u_prev, const ControlVector& u) {
  // Reports the worst offender (relative to its window), not the first.
  const ControlVector du = u - u_prev;
  double worst = 1.0;
  std::string what;
  char text[160];
  for (int i = 0; i < control::kDofs; ++i) {
    const double lim = axis_acceleration(p, i) * p.period;
    const double ratio = std::abs(du(i)) / lim;
    if (!(std::abs(du(i)) <= lim + kWindowTol) && !(ratio <= worst)) {
      worst = ratio;
      std::snprintf(text, sizeof text, "axis %d steps by %.6g (window %.6g, %.3gx)", i, du(i), lim,
                    ratio);
      what = text;
    }
  }
  const control::WheelVector dw =
      control::mecanum_wheel_speeds(env().model.base, du.segment<control::kBaseDofs>(5));
  for (int w = 0; w < control::kWheels; ++w) {
    const double lim = p.wheel_acceleration_limit * p.period;
    const double ratio = std::abs(dw(w)) / lim;
    if (!(std::abs(dw(w)) <= lim + kWindowTol) && !(ratio <= worst)) {
      worst = ratio;
      std::snprintf(text, sizeof text, "wheel %d steps by %.6g rad/s (window %.6g, %.3gx)", w,
                    dw(w), lim, ratio);
      what = text;
    }
  }
  if (what.empty()) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << what;
}

// How many periods the slowest axis or wheel needs to brake u to rest at its limit.
double periods_to_rest(const control::ControllerParams& p, const ControlVector& u) {
  double n = 0.0;
  for (int i = 0; i < control::kDofs; ++i) {
    n = std::max(n, std::abs(u(i)) / (axis_acceleration(p, i) * p.period));
  }
  const control::WheelVector w =
      control::mecanum_wheel_speeds(env().model.base, u.segment<control::kBaseDofs>(5));
  return std::max(n, w.cwiseAbs().maxCoeff() / (p.wheel_acceleration_limit * p.period));
}

// u = s · u_prev with s in [0, 1): the same direction, slower (for the whole u and so for the
// base twist: the base keeps the path it was on).
::testing::AssertionResult scaled_down(const ControlVector& u_prev, const ControlVector& u) {
  const double n2 = u_prev.squaredNorm();
  if (n2 == 0.0) {
    return u.isZero(0.0) ? ::testing::AssertionSuccess()
                         : ::testing::AssertionFailure() << "moves again from rest";
  }
  const double s = u.dot(u_prev) / n2;
  const double off = (u - s * u_prev).norm();
  if (!(s >= 0.0 && s < 1.0 && off <= kParallelTol * std::sqrt(n2))) {
    return ::testing::AssertionFailure()
           << "not a scaled-down copy: s = " << s << ", off the line by " << off;
  }
  const auto b_prev = u_prev.segment<control::kBaseDofs>(5);
  const auto b = u.segment<control::kBaseDofs>(5);
  if ((b - s * b_prev).norm() > kParallelTol * std::max(b_prev.norm(), 1e-300)) {
    return ::testing::AssertionFailure() << "the base twist turned";
  }
  return ::testing::AssertionSuccess();
}

bool all_finite(const control::ControlOutput& c) {
  return c.u.allFinite() && c.camera_twist_e.allFinite() && !std::isnan(c.min_obstacle_distance) &&
         std::isfinite(c.min_altitude);
}

// Before the event: following the operator in orbit, and really moving.
void expect_moving(const RigRun& run) {
  ASSERT_GE(run.next_cycle(), kEventCycle);
  const Sample& s = run.at(kEventCycle - 1);
  ASSERT_EQ(s.state, SupervisorState::teleop_orbit);
  ASSERT_EQ(s.stop_reasons, kStopNone);
  // 0.12 m/s asked of the camera for 3 s: the base carries most of it (Q weights the base
  // more, but the orbit needs the base to circle). 0.02 m/s is well clear of 0.
  ASSERT_GT(s.u.segment<control::kBaseDofs>(5).head<2>().norm(), 0.02) << "base at rest";
  ASSERT_GT(s.true_wheel_velocity.cwiseAbs().maxCoeff(), 0.2) << "wheels at rest (rad/s)";
  for (std::int64_t k = 1; k < kEventCycle; ++k) {
    ASSERT_EQ(run.at(k).stop_reasons, kStopNone) << "cycle " << k;
  }
}

// From cycle k_react (the first braking one) on, while the cause persists up to k_end: every
// cycle brakes within the window along the last direction, reaches exactly 0 within
// periods_to_rest + 2 cycles, stays there; state STOPPING while moving, IDLE once at rest.
void expect_safe_stop(const RigRun& run, std::int64_t k_react, std::int64_t k_end,
                      std::uint32_t reason) {
  const control::ControllerParams& p = run.rig().params();
  const double n_rest = periods_to_rest(p, run.at(k_react - 1).u);
  ASSERT_GT(n_rest, 5.0) << "the robot must be moving when the stop starts";
  std::int64_t k_zero = -1;
  for (std::int64_t k = k_react; k < k_end; ++k) {
    const Sample& prev = run.at(k - 1);
    const Sample& s = run.at(k);
    ASSERT_NE(s.stop_reasons & reason, 0u) << "cycle " << k << " reasons " << s.stop_reasons;
    ASSERT_EQ(s.stop_reasons & (kStopFault | kStopController), 0u) << "cycle " << k;
    ASSERT_TRUE(within_window(p, prev.u, s.u)) << "cycle " << k;
    ASSERT_TRUE(scaled_down(prev.u, s.u)) << "cycle " << k;
    const SupervisorState expected =
        prev.u.isZero(0.0) ? SupervisorState::idle : SupervisorState::stopping;
    ASSERT_EQ(s.state, expected) << "cycle " << k << ": " << name(s.state);
    if (k_zero < 0 && s.u.isZero(0.0)) {
      k_zero = k;
    }
  }
  ASSERT_GE(k_zero, 0) << "never reached rest";
  const double braking_cycles = static_cast<double>(k_zero - k_react + 1);
  EXPECT_LE(braking_cycles, n_rest + 2.0);
  EXPECT_GE(braking_cycles, n_rest - 1.0) << "stopped faster than the limits allow";
  EXPECT_EQ(run.last().state, SupervisorState::idle);
}

// After the cause is gone: TELEOP within `within` cycles, then the controller picks up from rest
// within the window, and the robot moves again.
void expect_resumes(RigRun& run, std::int64_t within) {
  const std::int64_t k0 = run.next_cycle();
  run.run_for(within + 250);
  std::int64_t k_teleop = -1;
  for (std::int64_t k = k0; k < run.next_cycle(); ++k) {
    if (run.at(k).state == SupervisorState::teleop_orbit) {
      k_teleop = k;
      break;
    }
  }
  ASSERT_GE(k_teleop, 0) << "TELEOP never resumed";
  EXPECT_LE(k_teleop - k0, within);
  for (std::int64_t k = k_teleop; k < run.next_cycle(); ++k) {
    ASSERT_EQ(run.at(k).state, SupervisorState::teleop_orbit) << "cycle " << k;
    ASSERT_EQ(run.at(k).stop_reasons, kStopNone) << "cycle " << k;
    ASSERT_TRUE(within_window(run.rig().params(), run.at(k - 1).u, run.at(k).u)) << "cycle " << k;
  }
  EXPECT_GT(run.last().u.segment<control::kBaseDofs>(5).head<2>().norm(), 0.02)
      << "follows the operator again";
}

// ---- row 1: operator command stale, deadman released ------------------------------------------

TEST(FaultTableOperator, StaleCommandDeceleratesAfterTheTimeoutThenResumes) {
  RigRun run;
  run.run_until(kEventCycle);
  expect_moving(run);
  const std::int64_t stamp = run.at(kEventCycle - 1).t_ns;  // the last command that arrives
  run.op().freeze();
  run.run_for(600);  // timeout 0.25 s + a stop of ~270 cycles (1.1 s), with room
  ASSERT_EQ(run.op().last_stamp_ns(), stamp);

  const std::int64_t timeout = supervisor_limits_from(env().cfg).operator_timeout_ns;
  std::int64_t k_react = -1;
  for (std::int64_t k = kEventCycle; k < run.next_cycle(); ++k) {
    const Sample& s = run.at(k);
    if (s.t_ns - stamp <= timeout) {
      // Within the timeout the last command still counts: follow it, within the window.
      ASSERT_EQ(s.stop_reasons, kStopNone) << "cycle " << k;
      ASSERT_EQ(s.state, SupervisorState::teleop_orbit) << "cycle " << k;
      ASSERT_TRUE(within_window(run.rig().params(), run.at(k - 1).u, s.u)) << "cycle " << k;
    } else if (k_react < 0) {
      k_react = k;
    }
  }
  ASSERT_GE(k_react, 0);
  EXPECT_LE(static_cast<double>(k_react - kEventCycle), 1e-9 * timeout / run.period() + 1.0);
  EXPECT_EQ(run.at(k_react).state, SupervisorState::stopping);
  expect_safe_stop(run, k_react, run.next_cycle(), kStopOperator);
  EXPECT_EQ(run.last().stop_reasons, kStopOperator);
  EXPECT_EQ(run.last().counters.operator_stops, 1);
  EXPECT_EQ(run.last().counters.faults, 0);

  run.op().pass();
  expect_resumes(run, 1);
}

TEST(FaultTableOperator, DeadmanReleasedDeceleratesAtOnceThenResumes) {
  RigRun run;
  run.run_until(kEventCycle);
  expect_moving(run);
  run.op().release();
  // 2.4 s: the stop takes ~270 cycles here (the wheel acceleration limit binds: 7.8 rad/s at
  // 7.3 rad/s^2), then the simulated wheels follow through their 50 ms lag.
  run.run_for(600);
  EXPECT_EQ(run.at(kEventCycle).state, SupervisorState::stopping);
  expect_safe_stop(run, kEventCycle, run.next_cycle(), kStopOperator);
  EXPECT_EQ(run.last().counters.operator_stops, 1);
  // The simulated robot comes to rest too (no drive was told anything but a ramp to zero).
  EXPECT_LT(run.last().true_wheel_velocity.cwiseAbs().maxCoeff(), 1e-3);

  run.op().pass();
  expect_resumes(run, 1);
}

// ---- row 2: QP iteration cap / infeasible ------------------------------------------------

struct CapRun {
  std::int64_t cycles = 0;
  std::int64_t capped = 0;
  std::int64_t brakes = 0;
  double max_base_speed = 0.0;
  double min_altitude = 0.0;  // camera and fingertips, m
};

// The whole scenario with control.qp_max_iterations = cap. Every cycle either follows the QP's
// own answer (optimal, or capped but primal feasible: it respects every hard row and bound, only
// its optimality is unproven) or, when the QP gave none, brakes from the last command
// (kStopController, scaled down). Either way u stays in the acceleration window, the counters
// count what happened, and the altitude floor holds.
// cycles: how many to run (0: the whole scenario).
CapRun run_with_cap(int cap, const Scenario& scenario = env().scenario, std::int64_t cycles = 0) {
  OrbitdConfig cfg = env().cfg;
  cfg.control.qp_max_iterations = cap;
  RigRun run(cfg, scenario);
  run.run_until(cycles > 0 ? cycles : run.rig().cycles());
  const control::ControllerParams& p = run.rig().params();
  EXPECT_EQ(p.max_iterations, cap);

  CapRun r;
  r.cycles = run.next_cycle();
  double min_altitude = 1e9;
  for (std::int64_t k = 0; k < run.next_cycle(); ++k) {
    const ControlVector u_prev = k > 0 ? run.at(k - 1).u : ControlVector::Zero();
    const Sample& s = run.at(k);
    EXPECT_EQ(s.fault_causes, kCauseNone) << "cycle " << k;
    EXPECT_EQ(s.state, SupervisorState::teleop_orbit) << "cycle " << k << ": " << name(s.state);
    if (!s.u.allFinite()) {
      ADD_FAILURE() << "cycle " << k << ": u not finite";
      break;
    }
    r.capped += s.control.status == control::qp::Status::iteration_limit ? 1 : 0;
    if ((s.stop_reasons & kStopController) != 0) {
      ++r.brakes;
      EXPECT_TRUE(s.control.fallback) << "cycle " << k;
      EXPECT_TRUE(scaled_down(u_prev, s.u)) << "cycle " << k;
    } else {
      EXPECT_EQ(s.stop_reasons, kStopNone) << "cycle " << k;
      EXPECT_FALSE(s.control.fallback) << "cycle " << k;
      EXPECT_TRUE(s.control.status == control::qp::Status::optimal ||
                  s.control.status == control::qp::Status::iteration_limit)
          << "cycle " << k;
      EXPECT_EQ(s.u, s.control.u) << "cycle " << k << ": the QP's answer is what is sent";
      for (int i = 0; i < control::kArmJoints; ++i) {
        EXPECT_LE(std::abs(s.u(i)), p.arm_velocity_limit(i) + kWindowTol) << "cycle " << k;
      }
    }
    EXPECT_TRUE(within_window(p, u_prev, s.u)) << "cycle " << k;
    min_altitude = std::min({min_altitude, s.camera_altitude, s.control.min_altitude});
    r.max_base_speed = std::max(r.max_base_speed, s.u.segment<2>(5).norm());
    if (::testing::Test::HasFailure()) {
      break;  // one cycle's report is enough
    }
  }
  const SupervisorCounters& c = run.last().counters;
  EXPECT_EQ(c.qp_iteration_caps, r.capped) << "the counter counts the capped cycles";
  EXPECT_EQ(c.qp_fallbacks, r.brakes);
  // Safety on the measured state: the altitude row is hard and imposed bound_margin (5 mm)
  // inside z_min, which covers the overshoot of the 20 ms joint lag; no further tolerance.
  EXPECT_GE(min_altitude, scenario.z_min);
  r.min_altitude = min_altitude;
  std::printf(
      "[ qp cap %d, %s ] %lld cycles: %lld capped, %lld braked, max base speed %.3f m/s, "
      "min altitude (camera, fingertips) %.4f m\n",
      cap, scenario.source.substr(scenario.source.rfind('/') + 1).c_str(),
      static_cast<long long>(r.cycles), static_cast<long long>(r.capped),
      static_cast<long long>(r.brakes), r.max_base_speed, min_altitude);
  return r;
}

// With one iteration no solve of this scenario finishes, and the dual active-set iterate is not
// primal feasible before it is optimal: every cycle is capped, falls back and brakes from the
// last command, which is zero from the start. The robot never moves: safe, counted, in TELEOP.
TEST(FaultTableQp, IterationCapOfOneBrakesEveryCycleAndNeverMoves) {
  const CapRun r = run_with_cap(1, env().scenario, 2000);  // 8 s: the operator asks from 1 s
  EXPECT_EQ(r.capped, r.cycles);
  EXPECT_EQ(r.brakes, r.cycles);
  EXPECT_EQ(r.max_base_speed, 0.0);
}

// With two iterations the robot orbits and the cap is hit now and then (18 cycles measured: at
// the start, when the operator starts at 1 s and when he stops at 29.8 s, i.e. when the active
// set changes most): those cycles brake from the command of the cycle before, the next ones
// pick up inside the window again.
TEST(FaultTableQp, IterationCapOfTwoBrakesTheCappedCyclesWhileOrbiting) {
  const CapRun r = run_with_cap(2);
  EXPECT_GT(r.capped, 0);
  EXPECT_LT(r.capped, r.cycles / 10) << "most cycles still follow the QP";
  EXPECT_GT(r.brakes, 0);
  EXPECT_GT(r.max_base_speed, 0.1) << "the robot did orbit";
}

// The floor scenario pushes the camera onto z_min for 18 s: the capped cycles must not let it
// through (the brake only scales the last command down, which cannot cross a bound the last
// command respected by more than that command's own motion).
TEST(FaultTableQp, IterationCapOfTwoKeepsTheAltitudeFloor) {
  const CapRun r = run_with_cap(2, env().floor);
  EXPECT_GT(r.capped, 0);
  EXPECT_LT(r.min_altitude, env().floor.z_min + 0.01) << "the floor bound was reached";
}

TEST(FaultTableQp, DefaultCapIsNeverHitOnTheScenario) {
  // The reference for the two above: with the shipped cap (100) nothing is capped, so the counts
  // above come from the cap and not from the scenario.
  const CapRun r = run_with_cap(env().cfg.control.qp_max_iterations);
  EXPECT_EQ(r.capped, 0);
  EXPECT_EQ(r.brakes, 0);
}

// "QP reports infeasible": a person (a 0.15 m radius, 1.8 m tall cylinder) steps up to the base
// inside its clearance r_r (0.15 m) while it moves at 0.25 m/s. Only the scanner sees the person,
// at its next scan. No command within the acceleration window can restore the clearance at
// once, so the controller's first QP is infeasible. DESIGN §5: the reaction is the last good
// command scaled down, decelerating, counted; in every case u stays in the window (axes and
// wheels), since the drives cannot do more and a step is what the window exists to prevent.
RigRun run_with_person(double gap, double bearing) {
  RigRun run;
  run.run_until(kEventCycle);
  expect_moving(run);
  const control::BasePose p = run.rig().simulator().base_pose();
  const double hx = 0.5 * env().model.footprint.length;
  const double hy = 0.5 * env().model.footprint.width;
  const double radius = 0.15;
  // From base_link along `bearing` (base frame) to the footprint's edge, then gap + radius on.
  const double c = std::abs(std::cos(bearing));
  const double s = std::abs(std::sin(bearing));
  const double to_edge = std::min(c > 1e-9 ? hx / c : 1e9, s > 1e-9 ? hy / s : 1e9);
  const double d = to_edge + gap + radius;
  const sim::SceneResult added = run.rig().simulator().scene().add_cylinder(
      {p.x + d * std::cos(p.theta + bearing), p.y + d * std::sin(p.theta + bearing), radius, 1.8});
  EXPECT_EQ(added, sim::SceneResult::ok);
  EXPECT_NEAR(run.rig().true_obstacle_distance(), gap, 1e-6) << "the person stands inside r_r";
  run.run_for(750);
  return run;
}

void expect_window_or_brake(const RigRun& run) {
  std::int64_t infeasible_cycles = 0;
  for (std::int64_t k = kEventCycle; k < run.next_cycle(); ++k) {
    const Sample& s = run.at(k);
    ASSERT_NE(s.state, SupervisorState::fault) << "cycle " << k;
    ASSERT_TRUE(within_window(run.rig().params(), run.at(k - 1).u, s.u))
        << "cycle " << k << (s.control.safety_saturated ? ": rows saturated to the window" : "");
    if ((s.stop_reasons & kStopController) != 0) {
      ++infeasible_cycles;
      ASSERT_TRUE(scaled_down(run.at(k - 1).u, s.u)) << "cycle " << k;
    }
  }
  EXPECT_EQ(run.last().counters.qp_fallbacks, infeasible_cycles);
}

// The QP is infeasible within the acceleration window here. Both once failed: ahead, a third
// solve dropped the window and the cycle followed it (a 5 rad/s step at a wheel in one cycle);
// beside, the saturated retry kept each axis' window but dropped the wheel rows (2.15x the wheel
// window). Now the retry's base window is wheel-safe and a conflict brakes.
TEST(FaultTableQp, PersonInsideTheClearanceAheadNeverStepsTheCommand) {
  expect_window_or_brake(run_with_person(0.12, 0.0));
}

TEST(FaultTableQp, PersonInsideTheClearanceBesideKeepsTheWheelWindow) {
  expect_window_or_brake(run_with_person(0.12, 0.5 * std::numbers::pi));
}

// ---- row 3: range sensor stale, NaN, no return ----------------------------------------------
// "Hold r_d, freeze the object estimate": first the freshness side on the known pivot, then the
// object side with the estimated pivot (FaultTableObject).

// The stamp of the last reading a sensor delivered before cycle k_event: it measures once per
// slot of its period, at the first read (one per cycle) inside the slot, stamped with that time.
std::int64_t last_reading_before(const RigRun& run, std::int64_t k_event, std::int64_t period_ns) {
  for (std::int64_t k = k_event - 1; k > 0; --k) {
    if (run.at(k).t_ns / period_ns != run.at(k - 1).t_ns / period_ns) {
      return run.at(k).t_ns;
    }
  }
  return run.at(0).t_ns;
}

enum class Sensor { scanner, wrist };

sim::SimRangeSensor& sensor(RigRun& run, Sensor which) {
  if (which == Sensor::scanner) {
    return run.rig().scanner();
  }
  return run.rig().wrist();
}

std::int64_t sensor_period_ns(RigRun& run, Sensor which) {
  const sim::SimConfig& c = run.rig().simulator().config();
  return which == Sensor::scanner ? c.scanner.period_ns : c.wrist.period_ns;
}

// No reaction while the newest usable reading is within the timeout; then a safe stop with
// kStopRange; IDLE; the sensor back → TELEOP at its next reading.
void expect_range_fault_reaction(Sensor which, sim::RangeFault fault) {
  RigRun run;
  run.run_until(kEventCycle);
  expect_moving(run);
  const int obstacles_before = run.at(kEventCycle - 1).obstacle_count;
  const std::int64_t period_ns = sensor_period_ns(run, which);
  const std::int64_t last_good = last_reading_before(run, kEventCycle, period_ns);
  sensor(run, which).set_fault(fault);
  run.run_for(600);  // timeout (<= 0.3 s) + a stop of ~270 cycles (1.1 s), with room

  const std::int64_t timeout = supervisor_limits_from(env().cfg).range_stale_timeout_ns;
  std::int64_t k_react = -1;
  for (std::int64_t k = kEventCycle; k < run.next_cycle(); ++k) {
    const Sample& s = run.at(k);
    // The bad reading never reaches the controller: its inputs and outputs stay finite, and the
    // scanner's obstacle points are the last good scan's.
    ASSERT_TRUE(all_finite(s.control)) << "cycle " << k;
    ASSERT_TRUE(s.u.allFinite()) << "cycle " << k;
    if (which == Sensor::scanner) {
      ASSERT_EQ(s.obstacle_count, obstacles_before) << "cycle " << k;
    }
    if (s.t_ns - last_good <= timeout) {
      ASSERT_EQ(s.stop_reasons, kStopNone) << "cycle " << k << ": no reaction within the timeout";
      ASSERT_EQ(s.state, SupervisorState::teleop_orbit) << "cycle " << k;
      ASSERT_TRUE(within_window(run.rig().params(), run.at(k - 1).u, s.u)) << "cycle " << k;
    } else if (k_react < 0) {
      k_react = k;
    }
  }
  ASSERT_GE(k_react, 0);
  // The first cycle beyond the timeout reacts, no later.
  EXPECT_GT(run.at(k_react).t_ns - last_good, timeout);
  EXPECT_LE(run.at(k_react).t_ns - last_good, timeout + run.period_ns());
  expect_safe_stop(run, k_react, run.next_cycle(), kStopRange);
  EXPECT_EQ(run.last().stop_reasons, kStopRange);
  EXPECT_EQ(run.last().counters.range_stops, 1);
  EXPECT_EQ(run.last().counters.operator_stops, 0);
  EXPECT_EQ(run.last().counters.faults, 0) << "a sensor stop is not a FAULT";

  sensor(run, which).set_fault(sim::RangeFault::none);
  // Its next reading comes at the next slot: at most one sensor period (plus the cycle that
  // collects it) later.
  expect_resumes(run, period_ns / run.period_ns() + 1);
}

// The object side of row 3, with the pivot from the wrist estimator: a blinded camera (frames on
// time, no return in any ray) or one sending NaN freezes the pivot exactly where it was; blinded,
// orbit goes on about the frozen pivot until timeouts.object_lost has passed without a confident
// frame, then stops safely ("object lost", not a FAULT); NaN is no reading at all, so the range
// timeout stops it first. The camera back: the object is found at its next frame, orbit resumes.
void expect_object_fault_reaction(sim::RangeFault fault, std::int64_t timeout_ns,
                                  std::uint32_t reason) {
  RigRun run(env().cfg, env().estimated);
  run.run_until(kEventCycle);
  const Sample& before = run.at(kEventCycle - 1);
  ASSERT_EQ(before.state, SupervisorState::teleop_orbit);
  ASSERT_FALSE(before.object_lost);
  const std::int64_t wrist_period_ns = run.rig().simulator().config().wrist.period_ns;
  const std::int64_t last_good = last_reading_before(run, kEventCycle, wrist_period_ns);
  const Eigen::Vector3d pivot = before.pivot_w;
  run.rig().wrist().set_fault(fault);
  run.run_for(timeout_ns / run.period_ns() + 400);

  std::int64_t k_react = -1;
  for (std::int64_t k = kEventCycle; k < run.next_cycle(); ++k) {
    const Sample& s = run.at(k);
    ASSERT_EQ(s.pivot_w, pivot) << "cycle " << k << ": the pivot must stay frozen";
    ASSERT_TRUE(s.u.allFinite()) << "cycle " << k;
    // (The estimator's "lost" holds from the timeout on; the range timeout from just after it.)
    if (s.t_ns - last_good < timeout_ns) {
      ASSERT_EQ(s.stop_reasons, kStopNone) << "cycle " << k << ": no reaction within the timeout";
    } else if (k_react < 0 && s.stop_reasons != kStopNone) {
      k_react = k;
    }
  }
  ASSERT_GE(k_react, 0);
  // "Lost" is judged on the frames (30 Hz): within one frame period and a cycle of the timeout.
  EXPECT_LE(run.at(k_react).t_ns - last_good, timeout_ns + wrist_period_ns + run.period_ns());
  expect_safe_stop(run, k_react, run.next_cycle(), reason);
  EXPECT_EQ(run.last().counters.faults, 0) << "a sensor stop is not a FAULT";

  run.rig().wrist().set_fault(sim::RangeFault::none);
  const std::int64_t k0 = run.next_cycle();
  run.run_for(wrist_period_ns / run.period_ns() + 3);
  EXPECT_EQ(run.last().state, SupervisorState::teleop_orbit);
  EXPECT_FALSE(run.last().object_lost);
  EXPECT_LE((run.last().pivot_w - pivot).norm(), 0.03) << "the same face is found again";
  EXPECT_GT(run.next_cycle(), k0);
}

TEST(FaultTableObject, WristBlindedKeepsThePivotThenStopsOrbitWhenTheObjectIsLost) {
  const std::int64_t lost_ns = std::llround(env().cfg.timeouts.object_lost * 1e9);
  expect_object_fault_reaction(sim::RangeFault::no_return, lost_ns, kStopObjectLost);
}

TEST(FaultTableObject, WristNanKeepsThePivotAndStopsAfterTheRangeTimeout) {
  expect_object_fault_reaction(
      sim::RangeFault::nan, supervisor_limits_from(env().cfg).range_stale_timeout_ns, kStopRange);
}

TEST(FaultTableRange, ScannerStaleStopsAfterTheTimeoutThenResumes) {
  expect_range_fault_reaction(Sensor::scanner, sim::RangeFault::stale);
}

TEST(FaultTableRange, ScannerNanNeverReachesTheControllerAndStopsAfterTheTimeout) {
  expect_range_fault_reaction(Sensor::scanner, sim::RangeFault::nan);
}

TEST(FaultTableRange, WristStaleStopsAfterTheTimeoutThenResumes) {
  expect_range_fault_reaction(Sensor::wrist, sim::RangeFault::stale);
}

TEST(FaultTableRange, WristNanStopsAfterTheTimeoutThenResumes) {
  expect_range_fault_reaction(Sensor::wrist, sim::RangeFault::nan);
}

// no_return is not a fault: every ray without an echo is what a scanner reports when nothing is
// within its range (an open room beyond 5.6 m), and the URG reports exactly that per ray; the
// reading itself arrived on time and is well formed. Stopping on it would stop the robot in
// every open space. Nor does it clear the scan memory: a ray without an echo proves no free space
// (a black or glossy surface returns nothing either), so what was seen stays offered until the
// memory's time runs out.
TEST(FaultTableRange, ScannerNoReturnIsNotAFault) {
  RigRun run;
  run.run_until(kEventCycle);
  expect_moving(run);
  ASSERT_GT(run.at(kEventCycle - 1).obstacle_count, 0) << "the scanner sees the cube";
  run.rig().scanner().set_fault(sim::RangeFault::no_return);
  run.run_for(500);  // 2 s: far beyond the 0.3 s timeout
  for (std::int64_t k = kEventCycle; k < run.next_cycle(); ++k) {
    ASSERT_EQ(run.at(k).state, SupervisorState::teleop_orbit) << "cycle " << k;
    ASSERT_EQ(run.at(k).stop_reasons, kStopNone) << "cycle " << k;
  }
  EXPECT_EQ(run.last().obstacle_count, run.at(kEventCycle - 1).obstacle_count);
  EXPECT_GT(run.last().obstacle_count, 0);
}

// ---- row 4: drive feedback missing -------------------------------------------------------------

enum class Device { arm, base };

void drop(RigRun& run, Device d, int cycles) {
  if (d == Device::arm) {
    run.rig().arm().drop_feedback(cycles);
  } else {
    run.rig().base().drop_feedback(cycles);
  }
}

std::int64_t missed(const Sample& s, Device d) {
  return d == Device::arm ? s.counters.arm_feedback_missed : s.counters.base_feedback_missed;
}

// After a FAULT: latched without a reset; a reset with the deadman released → IDLE; engaged
// again → TELEOP. Leaves the run following the operator.
void expect_latched_until_reset(RigRun& run, std::uint32_t cause) {
  run.run_for(100);
  const std::int64_t faults = run.last().counters.faults;
  for (std::int64_t k = run.next_cycle() - 100; k < run.next_cycle(); ++k) {
    const Sample& s = run.at(k);
    ASSERT_EQ(s.state, SupervisorState::fault) << "cycle " << k;
    ASSERT_EQ(s.fault_causes, cause) << "cycle " << k;
    ASSERT_EQ(s.stop_reasons, kStopFault) << "cycle " << k;
    ASSERT_TRUE(s.u.isZero(0.0)) << "cycle " << k;
  }
  run.op().request_reset(/*engaged=*/false);
  run.op().release();
  const Sample& reset = run.step();
  EXPECT_EQ(reset.state, SupervisorState::idle);
  EXPECT_EQ(reset.fault_causes, kCauseNone);
  EXPECT_TRUE(reset.u.isZero(0.0));
  EXPECT_EQ(reset.counters.resets, 1);
  run.run_for(10);
  for (std::int64_t k = run.next_cycle() - 10; k < run.next_cycle(); ++k) {
    ASSERT_EQ(run.at(k).state, SupervisorState::idle) << "cycle " << k;
    ASSERT_EQ(run.at(k).stop_reasons, kStopOperator) << "cycle " << k;
    ASSERT_TRUE(run.at(k).u.isZero(0.0)) << "cycle " << k;
  }
  EXPECT_EQ(run.last().counters.faults, faults) << "no second FAULT";
  run.op().pass();
  expect_resumes(run, 1);
}

void expect_feedback_loss_reaction(Device d) {
  RigRun run;
  run.run_until(kEventCycle);
  expect_moving(run);
  const control::ControllerParams& p = run.rig().params();
  const int n = env().cfg.timeouts.drive_missed_cycles;
  ASSERT_GE(n, 2);

  // One cycle: bridged with the last feedback, counted, nothing else.
  drop(run, d, 1);
  const Sample& one = run.step();
  const Sample& before = run.at(kEventCycle - 1);
  EXPECT_EQ(one.state, SupervisorState::teleop_orbit);
  EXPECT_EQ(one.stop_reasons, kStopNone);
  EXPECT_EQ(one.fault_causes, kCauseNone);
  EXPECT_EQ(missed(one, d), 1);
  EXPECT_EQ(missed(one, d == Device::arm ? Device::base : Device::arm), 0);
  if (d == Device::arm) {
    EXPECT_EQ(one.q_measured, before.q_measured) << "the last feedback is reused";
  }
  EXPECT_TRUE(within_window(p, before.u, one.u));
  EXPECT_GT(one.u.segment<control::kBaseDofs>(5).norm(), 0.02) << "keeps following";

  // N-1 in a row: still no fault.
  run.run_for(50);
  drop(run, d, n - 1);
  const std::int64_t k1 = run.next_cycle();
  run.run_for(n - 1 + 50);
  for (std::int64_t k = k1; k < run.next_cycle(); ++k) {
    const Sample& s = run.at(k);
    ASSERT_EQ(s.state, SupervisorState::teleop_orbit) << "cycle " << k;
    ASSERT_EQ(s.stop_reasons, kStopNone) << "cycle " << k;
    ASSERT_TRUE(within_window(p, run.at(k - 1).u, s.u)) << "cycle " << k;
  }
  EXPECT_EQ(missed(run.last(), d), n);

  // N in a row: FAULT in the N-th, zero at once.
  drop(run, d, n);
  const std::int64_t k2 = run.next_cycle();
  run.run_for(n);
  for (std::int64_t k = k2; k < k2 + n - 1; ++k) {
    ASSERT_EQ(run.at(k).state, SupervisorState::teleop_orbit) << "cycle " << k;
  }
  const Sample& lost = run.last();
  EXPECT_EQ(lost.state, SupervisorState::fault);
  EXPECT_EQ(lost.fault_causes, kCauseFeedbackLost);
  EXPECT_EQ(lost.stop_reasons, kStopFault);
  EXPECT_TRUE(lost.u.isZero(0.0)) << "FAULT commands zero at once";
  EXPECT_GT(run.at(k2 + n - 2).u.norm(), 0.02) << "it was moving the cycle before";
  EXPECT_EQ(lost.counters.faults, 1);
  EXPECT_EQ(missed(lost, d), 2 * n);

  // The feedback is back from the next cycle on: still latched.
  expect_latched_until_reset(run, kCauseFeedbackLost);
}

TEST(FaultTableFeedback, ArmMissingOneCycleIsBridgedNCyclesFault) {
  expect_feedback_loss_reaction(Device::arm);
}

TEST(FaultTableFeedback, BaseMissingOneCycleIsBridgedNCyclesFault) {
  expect_feedback_loss_reaction(Device::base);
}

// ---- row 5: drive error flags ----------------------------------------------------------------

hal::DeviceStatus device_status(RigRun& run, Device d) {
  return d == Device::arm ? run.rig().arm().status() : run.rig().base().status();
}

void expect_drive_fault_reaction(Device d, std::uint32_t flag) {
  RigRun run;
  run.run_until(kEventCycle);
  expect_moving(run);
  if (d == Device::arm) {
    run.rig().arm().set_drive_faults(flag);
  } else {
    run.rig().base().set_drive_faults(flag);
  }
  const Sample& hit = run.step();
  EXPECT_EQ(hit.state, SupervisorState::fault) << "in that very cycle";
  EXPECT_EQ(hit.fault_causes, kCauseDrive);
  EXPECT_EQ(hit.stop_reasons, kStopFault);
  EXPECT_NE(hit.drive_faults & flag, 0u);
  EXPECT_TRUE(hit.u.isZero(0.0));

  // The simulated drives stop: every axis' true speed falls monotonically (lag towards 0, under
  // the acceleration limit) and is at rest after 2 s, which is more than the slowest stop
  // v0/a + 20 τ (wheels: < 0.5 s + 20 · 0.05 s) needs.
  run.run_for(500);
  for (std::int64_t k = kEventCycle + 1; k < run.next_cycle(); ++k) {
    const Sample& prev = run.at(k - 1);
    const Sample& s = run.at(k);
    ASSERT_EQ(s.state, SupervisorState::fault) << "cycle " << k;
    ASSERT_TRUE(s.u.isZero(0.0)) << "cycle " << k;
    for (int j = 0; j < control::kArmJoints; ++j) {
      ASSERT_LE(std::abs(s.true_qd(j)), std::abs(prev.true_qd(j)) + 1e-12) << "cycle " << k;
    }
    for (int w = 0; w < control::kWheels; ++w) {
      ASSERT_LE(std::abs(s.true_wheel_velocity(w)), std::abs(prev.true_wheel_velocity(w)) + 1e-12)
          << "cycle " << k;
    }
  }
  EXPECT_LT(run.last().true_qd.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(run.last().true_wheel_velocity.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NE(device_status(run, d).faults & flag, 0u) << "latched in the drive";
  EXPECT_EQ(run.last().fault_causes, kCauseDrive);

  // A reset with the deadman held is ignored: the drive stays faulted, so does the supervisor.
  run.op().request_reset(/*engaged=*/true);
  const Sample& ignored = run.step();
  EXPECT_EQ(ignored.state, SupervisorState::fault);
  EXPECT_EQ(ignored.counters.resets, 0);
  EXPECT_NE(device_status(run, d).faults & flag, 0u);

  // With the deadman released: the drives are reset (the sim clears the flag) → IDLE.
  run.op().request_reset(/*engaged=*/false);
  run.op().release();
  const Sample& reset = run.step();
  EXPECT_EQ(reset.state, SupervisorState::idle);
  EXPECT_EQ(reset.counters.resets, 1);
  EXPECT_EQ(device_status(run, d).faults, hal::kFaultNone);
  EXPECT_TRUE(device_status(run, d).enabled);
  const Sample& after = run.step();
  EXPECT_EQ(after.state, SupervisorState::idle) << "the flags are gone: no FAULT again";
  EXPECT_EQ(after.drive_faults, hal::kFaultNone);
  EXPECT_EQ(after.counters.faults, 1);
  run.op().pass();
  expect_resumes(run, 1);
}

TEST(FaultTableDrive, ArmOverCurrentFaultsAtOnceLatchedUntilReset) {
  expect_drive_fault_reaction(Device::arm, hal::kFaultOverCurrent);
}
TEST(FaultTableDrive, BaseI2tFaultsAtOnceLatchedUntilReset) {
  expect_drive_fault_reaction(Device::base, hal::kFaultI2t);
}
TEST(FaultTableDrive, ArmOverTemperatureFaultsAtOnceLatchedUntilReset) {
  expect_drive_fault_reaction(Device::arm, hal::kFaultOverTemperature);
}
TEST(FaultTableDrive, BaseOverTemperatureFaultsAtOnceLatchedUntilReset) {
  expect_drive_fault_reaction(Device::base, hal::kFaultOverTemperature);
}
TEST(FaultTableDrive, ArmCommTimeoutFaultsAtOnceLatchedUntilReset) {
  expect_drive_fault_reaction(Device::arm, hal::kFaultCommTimeout);
}
TEST(FaultTableDrive, BaseCommTimeoutFaultsAtOnceLatchedUntilReset) {
  expect_drive_fault_reaction(Device::base, hal::kFaultCommTimeout);
}

// ---- row 6: configuration ------------------------------------------------------------------

// An invalid config file is refused at start by load_config: test/firmware/config_test.cpp.
// At run time the same row is kCauseConfiguration: a measured state the kinematics cannot use.
// The simulator cannot report an arm angle beyond a limit (set_arm_position clamps, the end stops
// hold), so the arm case goes through an encoder glitch between the simulated arm and the cycle
// (below); the base case through the simulator itself: odometry that turns NaN.
TEST(FaultTableConfiguration, NanOdometryFaultsAtOnceLatchedUntilReset) {
  RigRun run;
  run.run_until(kEventCycle);
  expect_moving(run);
  const control::BasePose good = run.rig().simulator().base_pose();
  run.rig().simulator().set_base_pose({std::nan(""), good.y, good.theta});
  const Sample& hit = run.step();
  EXPECT_EQ(hit.state, SupervisorState::fault);
  EXPECT_EQ(hit.fault_causes, kCauseConfiguration);
  EXPECT_EQ(hit.stop_reasons, kStopFault);
  EXPECT_TRUE(hit.u.isZero(0.0));
  EXPECT_TRUE(hit.u.allFinite());
  run.run_for(5);
  run.rig().simulator().set_base_pose(good);  // odometry sane again: still latched
  expect_latched_until_reset(run, kCauseConfiguration);
}

// The simulated arm behind an encoder that can jump: joint j reads `offset` rad off.
class GlitchArm final : public hal::Arm {
 public:
  explicit GlitchArm(hal::Arm& inner) : inner_(inner) {}
  void glitch(int joint, double offset) {
    joint_ = joint;
    offset_ = offset;
  }
  hal::IoResult enable(bool on) noexcept override { return inner_.enable(on); }
  hal::IoResult read(hal::ArmFeedback& out) noexcept override {
    const hal::IoResult r = inner_.read(out);
    if (joint_ >= 0) {
      out.position[static_cast<std::size_t>(joint_)] += offset_;
    }
    return r;
  }
  hal::IoResult write_velocity(
      const std::array<double, hal::kArmJointCount>& qd) noexcept override {
    return inner_.write_velocity(qd);
  }
  hal::DeviceStatus status() const noexcept override { return inner_.status(); }
  hal::IoResult reset_faults() noexcept override { return inner_.reset_faults(); }

 private:
  hal::Arm& inner_;
  int joint_ = -1;
  double offset_ = 0.0;
};

TEST(FaultTableConfiguration, ArmAngleFarBeyondItsLimitFaultsAtOnce) {
  // The rig supplies the simulated robot; a second Cycle, built as the rig builds its own, reads
  // the arm through the glitching encoder. The rig's own cycle is never stepped.
  RigRun run;
  LockstepRig& rig = run.rig();
  GlitchArm arm(rig.arm());
  InjectedOperator op;
  op.attach(rig.scenario_operator());
  CycleOptions options;
  options.supervisor = supervisor_limits_from(env().cfg);
  options.pivot_w = env().scenario.cube_center;
  options.pivot_known = true;
  options.pivot_from_estimator = false;
  options.object_footprint =
      control::square_polygon(env().scenario.cube_center.head<2>(), 0.5 * env().scenario.cube_edge,
                              env().scenario.cube_yaw);
  Cycle cycle(env().model, rig.params(),
              CycleDevices{arm, rig.base(), rig.wrist_object(), rig.scanner(), rig.clock(), op},
              options);
  ASSERT_TRUE(cycle.start());
  const std::int64_t t0 = rig.simulator().time_ns();
  auto step = [&](std::int64_t k) {
    rig.clock().sleep_until_ns(t0 + k * run.period_ns());
    cycle.step();
    return cycle.record();
  };
  std::int64_t k = 0;
  for (; k < kEventCycle; ++k) {
    step(k);
  }
  ASSERT_EQ(cycle.record().supervisor_state, SupervisorState::teleop_orbit);
  ASSERT_GT(cycle.record().u.norm(), 0.02);
  // Joint 3 (index 2): its reading jumps 1 rad past the upper limit (tolerance is 0.05 rad).
  const auto& j3 = env().model.arm.joints[2];
  arm.glitch(2, j3.upper + 1.0 - rig.simulator().q()[2]);
  CycleRecord r = step(k++);
  EXPECT_EQ(r.supervisor_state, SupervisorState::fault);
  EXPECT_EQ(r.fault_causes, kCauseConfiguration);
  EXPECT_TRUE(r.u.isZero(0.0));
  EXPECT_TRUE(r.u.allFinite());
  arm.glitch(-1, 0.0);  // the encoder is right again: latched all the same
  for (int i = 0; i < 50; ++i) {
    r = step(k++);
    ASSERT_EQ(r.supervisor_state, SupervisorState::fault);
    ASSERT_TRUE(r.u.isZero(0.0));
  }
  op.request_reset(false);
  op.release();
  r = step(k++);
  EXPECT_EQ(r.supervisor_state, SupervisorState::idle);
  op.pass();
  r = step(k++);
  EXPECT_EQ(r.supervisor_state, SupervisorState::teleop_orbit);
}

}  // namespace
}  // namespace orbit::fw
