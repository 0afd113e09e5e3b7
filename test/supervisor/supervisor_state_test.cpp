// The supervisor alone, on hand-built evidence: every transition of the diagram in supervisor.hpp,
// the fault latch and its reset rules, the counters and BOOT. No clock, no devices: each test
// states the inputs of every cycle, so a failure names the transition that broke.
#include <gtest/gtest.h>

#include <cstdint>

#include "orbit/fw/supervisor.hpp"
#include "orbit/hal/status.hpp"

namespace orbit::fw {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT = 4 * kMs;  // one period

SupervisorLimits limits() {
  SupervisorLimits l;
  l.operator_timeout_ns = 250 * kMs;
  l.range_stale_timeout_ns = 300 * kMs;
  l.drive_missed_cycles = 5;
  l.overrun_fault_count = 5;
  return l;
}

// Everything healthy at time now: operator engaged with a command of this instant, fresh
// feedback, fresh range data, a moving robot.
SupervisorInputs nominal(std::int64_t now) {
  SupervisorInputs in;
  in.now_ns = now;
  in.operator_engaged = true;
  in.command_stamp_ns = now;
  in.mode = control::ControlMode::orbit;
  in.arm_fresh = true;
  in.base_fresh = true;
  in.last_usable_range_ns = now;
  in.at_rest = false;
  return in;
}

// A supervisor that has started and is following the operator in orbit.
class SupervisorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sup_.started();
    ASSERT_EQ(sup_.state(), SupervisorState::idle);
    const SupervisorDecision d = step(nominal(now_));
    ASSERT_EQ(sup_.state(), SupervisorState::teleop_orbit);
    ASSERT_EQ(d.action, SupervisorAction::follow);
  }
  // One cycle with the given evidence; the clock then advances by a period.
  SupervisorDecision step(SupervisorInputs in) {
    const SupervisorDecision d = sup_.update(in);
    now_ += kT;
    return d;
  }
  SupervisorInputs next() const { return nominal(now_); }
  void enter_fault_by_drive() {
    SupervisorInputs in = next();
    in.drive_faults = hal::kFaultOverCurrent;
    const SupervisorDecision d = step(in);
    ASSERT_EQ(sup_.state(), SupervisorState::fault);
    ASSERT_EQ(d.action, SupervisorAction::zero);
  }

  Supervisor sup_{limits()};
  std::int64_t now_ = 10'000 * kMs;
};

// ---- BOOT -----------------------------------------------------------------------------------

TEST(SupervisorBoot, CommandsZeroUntilStartedThenIdle) {
  Supervisor sup(limits());
  EXPECT_EQ(sup.state(), SupervisorState::boot);
  SupervisorInputs in = nominal(0);
  for (int k = 0; k < 3; ++k) {
    const SupervisorDecision d = sup.update(in);
    EXPECT_EQ(d.action, SupervisorAction::zero);
    EXPECT_EQ(d.stop_reasons, kStopNone);
    EXPECT_FALSE(d.reset_drives);
    EXPECT_EQ(sup.state(), SupervisorState::boot) << "an engaged operator cannot leave BOOT";
  }
  sup.started();
  EXPECT_EQ(sup.state(), SupervisorState::idle);
  EXPECT_EQ(sup.fault_causes(), kCauseNone);
  EXPECT_EQ(sup.counters().faults, 0);
}

TEST_F(SupervisorTest, StartedAgainDoesNotLeaveTeleop) {
  sup_.started();  // only BOOT → IDLE: a second call (a restarted loop) changes nothing
  EXPECT_EQ(sup_.state(), SupervisorState::teleop_orbit);
}

// ---- IDLE, TELEOP(orbit | pan), STOPPING ---------------------------------------------------

TEST(SupervisorIdle, StaysIdleAndBrakesWithoutAnEngagedOperator) {
  Supervisor sup(limits());
  sup.started();
  SupervisorInputs in = nominal(0);
  in.operator_engaged = false;
  in.at_rest = true;
  const SupervisorDecision d = sup.update(in);
  EXPECT_EQ(sup.state(), SupervisorState::idle);
  EXPECT_EQ(d.action, SupervisorAction::brake);
  EXPECT_EQ(d.stop_reasons, kStopOperator);
  EXPECT_EQ(sup.counters().operator_stops, 0) << "counted only when TELEOP is left";
}

TEST(SupervisorIdle, EngagedOperatorSelectsOrbitOrPan) {
  Supervisor sup(limits());
  sup.started();
  SupervisorInputs in = nominal(0);
  in.mode = control::ControlMode::pan;
  EXPECT_EQ(sup.update(in).action, SupervisorAction::follow);
  EXPECT_EQ(sup.state(), SupervisorState::teleop_pan);
  in.mode = control::ControlMode::orbit;  // mode switch inside TELEOP, no stop in between
  in.now_ns = in.command_stamp_ns = kT;
  EXPECT_EQ(sup.update(in).action, SupervisorAction::follow);
  EXPECT_EQ(sup.state(), SupervisorState::teleop_orbit);
}

TEST_F(SupervisorTest, DeadmanReleasedStopsThenIdleAtRest) {
  SupervisorInputs in = next();
  in.operator_engaged = false;
  SupervisorDecision d = step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::stopping);
  EXPECT_EQ(d.action, SupervisorAction::brake);
  EXPECT_EQ(d.stop_reasons, kStopOperator);
  EXPECT_EQ(sup_.counters().operator_stops, 1);
  for (int k = 0; k < 3; ++k) {  // still moving: keeps braking in STOPPING
    in = next();
    in.operator_engaged = false;
    d = step(in);
    EXPECT_EQ(sup_.state(), SupervisorState::stopping);
    EXPECT_EQ(d.action, SupervisorAction::brake);
  }
  in = next();
  in.operator_engaged = false;
  in.at_rest = true;
  d = step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::idle);
  EXPECT_EQ(d.action, SupervisorAction::brake);  // brake from zero is zero: never a step
  EXPECT_EQ(sup_.counters().operator_stops, 1) << "one stop, counted once";
}

TEST_F(SupervisorTest, StaleCommandStopsOnlyBeyondTheTimeout) {
  SupervisorInputs in = next();
  in.command_stamp_ns = in.now_ns - limits().operator_timeout_ns;  // exactly the timeout: fresh
  EXPECT_EQ(step(in).action, SupervisorAction::follow);
  EXPECT_EQ(sup_.state(), SupervisorState::teleop_orbit);
  in = next();
  in.command_stamp_ns = in.now_ns - limits().operator_timeout_ns - 1;
  const SupervisorDecision d = step(in);
  EXPECT_EQ(d.action, SupervisorAction::brake);
  EXPECT_EQ(d.stop_reasons, kStopOperator);
  EXPECT_EQ(sup_.state(), SupervisorState::stopping);
}

TEST_F(SupervisorTest, StaleRangeDataStopsOnlyBeyondItsTimeout) {
  SupervisorInputs in = next();
  in.last_usable_range_ns = in.now_ns - limits().range_stale_timeout_ns;
  EXPECT_EQ(step(in).action, SupervisorAction::follow);
  in = next();
  in.last_usable_range_ns = in.now_ns - limits().range_stale_timeout_ns - 1;
  const SupervisorDecision d = step(in);
  EXPECT_EQ(d.action, SupervisorAction::brake);
  EXPECT_EQ(d.stop_reasons, kStopRange);
  EXPECT_EQ(sup_.state(), SupervisorState::stopping);
  EXPECT_EQ(sup_.counters().range_stops, 1);
  EXPECT_EQ(sup_.counters().operator_stops, 0);
}

// Orbiting needs the object: lost, orbit stops (counted); pan is robot-centric and stays allowed,
// so the operator can look for the object again; found again, orbit resumes.
TEST_F(SupervisorTest, ObjectLostStopsOrbitButNotPan) {
  SupervisorInputs in = next();
  in.object_lost = true;
  SupervisorDecision d = step(in);
  EXPECT_EQ(d.action, SupervisorAction::brake);
  EXPECT_EQ(d.stop_reasons, kStopObjectLost);
  EXPECT_EQ(sup_.state(), SupervisorState::stopping);
  EXPECT_EQ(sup_.counters().object_lost_stops, 1);
  EXPECT_EQ(sup_.counters().range_stops, 0);

  in = next();
  in.object_lost = true;
  in.mode = control::ControlMode::pan;
  d = step(in);
  EXPECT_EQ(d.action, SupervisorAction::follow);
  EXPECT_EQ(d.stop_reasons, kStopNone);
  EXPECT_EQ(sup_.state(), SupervisorState::teleop_pan);

  in = next();
  d = step(in);  // orbit, object found
  EXPECT_EQ(d.action, SupervisorAction::follow);
  EXPECT_EQ(sup_.state(), SupervisorState::teleop_orbit);
  EXPECT_EQ(sup_.counters().object_lost_stops, 1);
}

TEST_F(SupervisorTest, OperatorBackDuringStoppingResumesTeleop) {
  SupervisorInputs in = next();
  in.operator_engaged = false;
  step(in);
  ASSERT_EQ(sup_.state(), SupervisorState::stopping);
  in = next();
  in.mode = control::ControlMode::pan;
  EXPECT_EQ(step(in).action, SupervisorAction::follow);
  EXPECT_EQ(sup_.state(), SupervisorState::teleop_pan);
}

TEST_F(SupervisorTest, StopRequestStopsAndStaysIdle) {
  SupervisorInputs in = next();
  in.stop_requested = true;
  SupervisorDecision d = step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::stopping);
  EXPECT_EQ(d.stop_reasons, kStopRequested);
  in = next();
  in.stop_requested = true;
  in.at_rest = true;
  d = step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::idle);
  in = next();
  in.stop_requested = true;
  d = step(in);  // an engaged operator does not restart a stopping orbitd
  EXPECT_EQ(sup_.state(), SupervisorState::idle);
  EXPECT_EQ(d.action, SupervisorAction::brake);
}

TEST_F(SupervisorTest, SeveralStopReasonsAreReportedTogether) {
  SupervisorInputs in = next();
  in.operator_engaged = false;
  in.last_usable_range_ns = in.now_ns - limits().range_stale_timeout_ns - 1;
  const SupervisorDecision d = step(in);
  EXPECT_EQ(d.stop_reasons, kStopOperator | kStopRange);
  EXPECT_EQ(sup_.counters().operator_stops, 1);
  EXPECT_EQ(sup_.counters().range_stops, 1);
}

// ---- controller fallback, iteration cap --------------------------------------------------

TEST_F(SupervisorTest, ControllerFallbackBrakesInsideTeleopAndIsCounted) {
  SupervisorInputs in = next();
  in.controller_fallback = true;
  in.qp_iteration_capped = true;
  SupervisorDecision d = step(in);
  EXPECT_EQ(d.action, SupervisorAction::brake);
  EXPECT_EQ(d.stop_reasons, kStopController);
  EXPECT_EQ(sup_.state(), SupervisorState::teleop_orbit) << "not a stop: the next QP may succeed";
  in = next();
  in.qp_iteration_capped = true;  // capped, but a usable (primal-feasible) answer: followed
  d = step(in);
  EXPECT_EQ(d.action, SupervisorAction::follow);
  EXPECT_EQ(sup_.counters().qp_fallbacks, 1);
  EXPECT_EQ(sup_.counters().qp_iteration_caps, 2);
}

// ---- drive feedback missing ----------------------------------------------------------------

void expect_feedback_loss_faults_after_n(bool arm) {
  Supervisor sup(limits());
  sup.started();
  std::int64_t now = 0;
  auto cycle = [&](bool fresh) {
    SupervisorInputs in = nominal(now);
    (arm ? in.arm_fresh : in.base_fresh) = fresh;
    now += kT;
    return sup.update(in);
  };
  cycle(true);
  const int n = limits().drive_missed_cycles;
  // N-1 missing, one fresh, N-1 missing: the streak restarts, never a fault.
  for (int round = 0; round < 2; ++round) {
    for (int k = 0; k < n - 1; ++k) {
      const SupervisorDecision d = cycle(false);
      EXPECT_EQ(d.action, SupervisorAction::follow) << "missed cycle " << k + 1;
      EXPECT_EQ(sup.state(), SupervisorState::teleop_orbit);
    }
    EXPECT_EQ(arm ? sup.arm_missed_streak() : sup.base_missed_streak(), n - 1);
    cycle(true);
    EXPECT_EQ(arm ? sup.arm_missed_streak() : sup.base_missed_streak(), 0);
  }
  for (int k = 0; k < n - 1; ++k) {
    cycle(false);
  }
  EXPECT_EQ(sup.state(), SupervisorState::teleop_orbit);
  const SupervisorDecision d = cycle(false);  // the N-th in a row
  EXPECT_EQ(sup.state(), SupervisorState::fault);
  EXPECT_EQ(d.action, SupervisorAction::zero);
  EXPECT_EQ(d.stop_reasons, kStopFault);
  EXPECT_EQ(sup.fault_causes(), kCauseFeedbackLost);
  const SupervisorCounters& c = sup.counters();
  EXPECT_EQ(arm ? c.arm_feedback_missed : c.base_feedback_missed, 3 * (n - 1) + 1);
  EXPECT_EQ(arm ? c.base_feedback_missed : c.arm_feedback_missed, 0);
  EXPECT_EQ(c.faults, 1);
}

TEST(SupervisorFeedback, ArmMissingNCyclesInARowFaultsNotFewer) {
  expect_feedback_loss_faults_after_n(true);
}
TEST(SupervisorFeedback, BaseMissingNCyclesInARowFaultsNotFewer) {
  expect_feedback_loss_faults_after_n(false);
}

// ---- immediate faults from every operating state -------------------------------------------

TEST_F(SupervisorTest, DriveFlagFaultsAtOnceFromTeleop) {
  enter_fault_by_drive();
  EXPECT_EQ(sup_.fault_causes(), kCauseDrive);
  EXPECT_EQ(sup_.counters().faults, 1);
}

TEST_F(SupervisorTest, DriveFlagFaultsAtOnceFromStopping) {
  SupervisorInputs in = next();
  in.operator_engaged = false;
  step(in);
  ASSERT_EQ(sup_.state(), SupervisorState::stopping);
  in = next();
  in.operator_engaged = false;
  in.drive_faults = hal::kFaultI2t;
  EXPECT_EQ(step(in).action, SupervisorAction::zero);
  EXPECT_EQ(sup_.state(), SupervisorState::fault);
}

TEST(SupervisorFault, DriveFlagFaultsAtOnceFromIdle) {
  Supervisor sup(limits());
  sup.started();
  SupervisorInputs in = nominal(0);
  in.operator_engaged = false;
  in.drive_faults = hal::kFaultOverTemperature;
  const SupervisorDecision d = sup.update(in);
  EXPECT_EQ(sup.state(), SupervisorState::fault);
  EXPECT_EQ(d.action, SupervisorAction::zero);
  EXPECT_EQ(d.stop_reasons, kStopFault);
}

TEST_F(SupervisorTest, OverrunsFaultAtKInARow) {
  SupervisorInputs in = next();
  in.overrun_streak = limits().overrun_fault_count - 1;
  EXPECT_EQ(step(in).action, SupervisorAction::follow);
  in = next();
  in.overrun_streak = limits().overrun_fault_count;
  EXPECT_EQ(step(in).action, SupervisorAction::zero);
  EXPECT_EQ(sup_.fault_causes(), kCauseOverruns);
}

TEST_F(SupervisorTest, UnusableConfigurationFaultsAtOnce) {
  SupervisorInputs in = next();
  in.configuration_ok = false;
  EXPECT_EQ(step(in).action, SupervisorAction::zero);
  EXPECT_EQ(sup_.state(), SupervisorState::fault);
  EXPECT_EQ(sup_.fault_causes(), kCauseConfiguration);
}

TEST_F(SupervisorTest, CausesPresentTogetherAreLatchedTogether) {
  SupervisorInputs in = next();
  in.configuration_ok = false;
  in.drive_faults = hal::kFaultCommTimeout;
  step(in);
  EXPECT_EQ(sup_.fault_causes(), kCauseDrive | kCauseConfiguration);
}

// ---- latch and reset --------------------------------------------------------------------------

TEST_F(SupervisorTest, FaultStaysLatchedAfterTheCauseIsGone) {
  enter_fault_by_drive();
  for (int k = 0; k < 100; ++k) {
    const SupervisorDecision d = step(next());  // drive healthy again, operator engaged
    ASSERT_EQ(d.action, SupervisorAction::zero);
    ASSERT_EQ(d.stop_reasons, kStopFault);
    ASSERT_FALSE(d.reset_drives);
    ASSERT_EQ(sup_.state(), SupervisorState::fault);
    ASSERT_EQ(sup_.fault_causes(), kCauseDrive);
  }
  EXPECT_EQ(sup_.counters().faults, 1);
}

TEST_F(SupervisorTest, ResetWithTheDeadmanHeldIsIgnored) {
  enter_fault_by_drive();
  SupervisorInputs in = next();
  in.reset_requested = true;  // operator_engaged stays true
  const SupervisorDecision d = step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::fault);
  EXPECT_FALSE(d.reset_drives) << "no drive is re-enabled on a held deadman";
  EXPECT_EQ(sup_.counters().resets, 0);
}

TEST_F(SupervisorTest, ResetWithTheDeadmanReleasedReturnsToIdle) {
  enter_fault_by_drive();
  SupervisorInputs in = next();
  in.operator_engaged = false;
  in.reset_requested = true;
  SupervisorDecision d = step(in);
  EXPECT_TRUE(d.reset_drives);
  EXPECT_EQ(d.action, SupervisorAction::zero) << "the reset cycle itself still commands zero";
  EXPECT_EQ(sup_.state(), SupervisorState::idle);
  EXPECT_EQ(sup_.fault_causes(), kCauseNone);
  EXPECT_EQ(sup_.counters().resets, 1);
  in = next();
  in.operator_engaged = false;
  in.at_rest = true;
  d = step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::idle);
  EXPECT_EQ(d.action, SupervisorAction::brake);
  d = step(next());  // engaged again
  EXPECT_EQ(sup_.state(), SupervisorState::teleop_orbit);
  EXPECT_EQ(d.action, SupervisorAction::follow);
}

TEST_F(SupervisorTest, ResetIsRefusedWhileANonDriveCauseRemains) {
  const int n = limits().drive_missed_cycles;
  for (int k = 0; k < n; ++k) {
    SupervisorInputs in = next();
    in.arm_fresh = false;
    step(in);
  }
  ASSERT_EQ(sup_.state(), SupervisorState::fault);
  SupervisorInputs in = next();
  in.arm_fresh = false;  // still no feedback
  in.operator_engaged = false;
  in.reset_requested = true;
  step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::fault);
  EXPECT_EQ(sup_.fault_causes(), kCauseFeedbackLost);
  EXPECT_EQ(sup_.counters().resets, 0);
  in = next();  // feedback back: now the reset is taken
  in.operator_engaged = false;
  in.reset_requested = true;
  step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::idle);
  EXPECT_EQ(sup_.counters().resets, 1);
}

TEST_F(SupervisorTest, ResetWithDriveFlagsStillPresentFaultsAgainNextCycle) {
  enter_fault_by_drive();
  SupervisorInputs in = next();
  in.operator_engaged = false;
  in.reset_requested = true;
  in.drive_faults = hal::kFaultOverTemperature;  // the reset is sent, the drive has not cleared
  SupervisorDecision d = step(in);
  EXPECT_TRUE(d.reset_drives);
  EXPECT_EQ(d.action, SupervisorAction::zero);
  EXPECT_EQ(sup_.state(), SupervisorState::idle);
  in = next();
  in.operator_engaged = false;
  in.drive_faults = hal::kFaultOverTemperature;  // still hot after the reset
  d = step(in);
  EXPECT_EQ(sup_.state(), SupervisorState::fault);
  EXPECT_EQ(d.action, SupervisorAction::zero);
  EXPECT_EQ(sup_.fault_causes(), kCauseDrive);
  EXPECT_EQ(sup_.counters().faults, 2);
  EXPECT_EQ(sup_.counters().resets, 1);
}

TEST_F(SupervisorTest, ResetRequestOutsideFaultChangesNothing) {
  SupervisorInputs in = next();
  in.operator_engaged = false;
  in.reset_requested = true;
  const SupervisorDecision d = step(in);
  EXPECT_FALSE(d.reset_drives);
  EXPECT_EQ(sup_.state(), SupervisorState::stopping);
  EXPECT_EQ(sup_.counters().resets, 0);
}

// A cause that appears while already in FAULT must be latched and shown too: the operator sees
// why a reset is refused (here: the arm's feedback has been lost since), and fault_causes() is
// documented as "latched while in FAULT".
TEST_F(SupervisorTest, CauseArisingWhileInFaultIsLatchedToo) {
  enter_fault_by_drive();
  for (int k = 0; k < limits().drive_missed_cycles; ++k) {
    SupervisorInputs in = next();
    in.arm_fresh = false;
    step(in);
  }
  EXPECT_EQ(sup_.state(), SupervisorState::fault);
  EXPECT_EQ(sup_.fault_causes(), kCauseDrive | kCauseFeedbackLost)
      << "feedback lost during FAULT is not reported, yet it blocks the reset";
}

// ---- counters ---------------------------------------------------------------------------------

TEST_F(SupervisorTest, CountersAccumulateOverSeveralEvents) {
  for (int round = 0; round < 3; ++round) {
    enter_fault_by_drive();
    SupervisorInputs in = next();
    in.operator_engaged = false;
    in.reset_requested = true;
    step(in);
    step(next());
    ASSERT_EQ(sup_.state(), SupervisorState::teleop_orbit);
  }
  SupervisorInputs in = next();
  in.base_fresh = false;
  step(in);
  const SupervisorCounters& c = sup_.counters();
  EXPECT_EQ(c.faults, 3);
  EXPECT_EQ(c.resets, 3);
  EXPECT_EQ(c.base_feedback_missed, 1);
  EXPECT_EQ(c.arm_feedback_missed, 0);
  EXPECT_EQ(c.operator_stops, 0) << "FAULT is not an operator stop";
}

TEST(SupervisorNames, EveryStateHasAName) {
  EXPECT_STREQ(to_string(SupervisorState::boot), "boot");
  EXPECT_STREQ(to_string(SupervisorState::idle), "idle");
  EXPECT_STREQ(to_string(SupervisorState::teleop_orbit), "teleop_orbit");
  EXPECT_STREQ(to_string(SupervisorState::teleop_pan), "teleop_pan");
  EXPECT_STREQ(to_string(SupervisorState::stopping), "stopping");
  EXPECT_STREQ(to_string(SupervisorState::fault), "fault");
}

}  // namespace
}  // namespace orbit::fw
