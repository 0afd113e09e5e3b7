// The youBot CAN drivers against the TMCL drive emulator over socketpairs, on the real clock: the
// normal cycle (feedback in URDF angles, setpoints in the right direction and units, odometry),
// the drive watchdog, every fault (missing replies, late replies, error flags, garbage, bus-off),
// reset, calibration and the gripper. References are the emulator's own state and youbot_driver's
// formulas written out here, not the driver's conversions.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "emulated_robot.hpp"
#include "orbit/fw/can_drives.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/config_error.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/hal/can/tmcl_parameters.hpp"
#include "orbit/hal/can/youbot_bus_layout.hpp"
#include "orbit/hal/can/youbot_units.hpp"

namespace orbit::fw {
namespace {

using hal::IoResult;
using sim::EmulatorFault;
using sim::EmulatorFaultKind;
using test::EmulatedRobot;

constexpr double kPi = std::numbers::pi;
constexpr std::int64_t kSecond = 1'000'000'000;
constexpr double kWheelTick = 2.0 * kPi * (364.0 / 9405.0) / 4000.0;

struct Setup {
  OrbitdConfig cfg = load_config(ORBIT_SOURCE_DIR "/config/orbitd.yaml");
  control::RobotModel model = robot_model_from_config(cfg);
};
const Setup& setup() {
  static const Setup s;
  return s;
}

// reply_timeout: the config's 1.5 ms is the bus budget's; tests on a shared 2-core machine wait
// 3.5 ms so that the emulator thread being descheduled is not a missed reply.
// drive_timeout: 1 s unless the drive watchdog is the subject (a loaded, sanitized test machine
// can hold the test thread off for more than the configured 100 ms).
std::unique_ptr<CanDrives> drives_on(const EmulatedRobot& robot, double period = 0.004,
                                     double reply_timeout = 0.0035, double drive_timeout = 1.0) {
  OrbitdConfig cfg = setup().cfg;
  cfg.can.reply_timeout = reply_timeout;
  cfg.can.drive_timeout = drive_timeout;
  return std::make_unique<CanDrives>(cfg, setup().model, period, control::BasePose{},
                                     robot.arm_fd(), robot.base_fd());
}

// youbot_driver's angle of a joint from its encoder (facts §1), independent of youbot_units.
double yd_joint_angle(int joint, std::int32_t ticks) {
  const double gears[5] = {1.0 / 156, 1.0 / 156, 1.0 / 100, 1.0 / 71, 1.0 / 71};
  const bool inverted[5] = {true, true, false, true, true};
  const double a = ticks / 4000.0 * gears[joint] * 2.0 * kPi;
  return inverted[joint] ? -a : a;
}

struct CycleResults {
  IoResult arm_read = IoResult::ok, base_read = IoResult::ok;
  IoResult arm_write = IoResult::ok, base_write = IoResult::ok;
  hal::ArmFeedback arm{};
  hal::BaseFeedback base{};
};

// n control cycles of `period` (4 ms unless the test's drives run slower) on the real clock: read
// both devices, then the setpoints.
CycleResults run_cycles(CanDrives& d, int n, const std::array<double, 5>& qd = {},
                        const control::BaseTwist& twist = control::BaseTwist::Zero(),
                        const std::function<void(const CycleResults&)>& each = {},
                        std::chrono::microseconds period = std::chrono::milliseconds(4)) {
  CycleResults r;
  auto next = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    next += period;
    std::this_thread::sleep_until(next);
    r.arm_read = d.arm().read(r.arm);
    r.base_read = d.base().read(r.base);
    r.arm_write = d.arm().write_velocity(qd);
    r.base_write = d.base().write_twist(twist.x(), twist.y(), twist.z());
    if (each) {
      each(r);
    }
  }
  return r;
}

TEST(YoubotCanDrives, InitializeLeavesTheWatchdogOffAndEnableArmsIt) {
  {
    EmulatedRobot robot;
    auto d = drives_on(robot, 0.004, 0.0035, 0.1);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));  // a slow start-up
    robot.stop();
    for (std::uint8_t m = 1; m <= 9; ++m) {
      EXPECT_EQ(robot.emulator().communication_timeout_ms(m), 0) << "module " << int(m);
      EXPECT_EQ(robot.emulator().status_flags(m) & hal::tmcl::flag::kCommTimeout, 0u);
    }
  }
  EmulatedRobot robot;
  auto d = drives_on(robot, 0.004, 0.0035, 0.1);
  EXPECT_EQ(d->arm().enable(true), IoResult::ok);
  EXPECT_EQ(d->base().enable(true), IoResult::ok);
  robot.stop();
  for (std::uint8_t m = 1; m <= 9; ++m) {
    EXPECT_EQ(robot.emulator().communication_timeout_ms(m), 100) << "module " << int(m);
  }
  EXPECT_EQ(d->arm().status().faults, hal::kFaultNone);
  EXPECT_EQ(d->bus_count(), 2);
}

TEST(YoubotCanDrives, ASilentDriveFailsInitializeNamingIt) {
  EmulatedRobot robot(sim::EmulatorConfig::two_buses(),
                      {EmulatorFault{EmulatorFaultKind::no_reply, 7}});
  try {
    drives_on(robot);
    FAIL() << "initialize must fail";
  } catch (const hal::CanError& e) {
    EXPECT_NE(std::string(e.what()).find("TMCL module 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no answer"), std::string::npos) << e.what();
  }
}

TEST(YoubotCanDrives, ArmFeedbackIsTheEmulatorsJointAnglesInTheUrdfConvention) {
  sim::EmulatorConfig config = sim::EmulatorConfig::two_buses();
  config.q = {1.0, 0.5, -2.0, 1.5, 3.0};
  EmulatedRobot robot(config);
  auto d = drives_on(robot);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  const CycleResults r = run_cycles(*d, 5);
  ASSERT_EQ(r.arm_read, IoResult::ok);
  ASSERT_TRUE(r.arm.fresh);
  robot.stop();
  for (int j = 0; j < 5; ++j) {
    const auto js = static_cast<std::size_t>(j);
    const std::int32_t ticks =
        robot.emulator().motor(hal::youbot::kArmJointModuleIds[js]).position_ticks();
    EXPECT_NEAR(r.arm.position[js], yd_joint_angle(j, ticks), 1e-12) << "joint " << j + 1;
    // One tick of J1/J2 is 1.0e-5 rad: the emulator rounds config.q to a tick.
    EXPECT_NEAR(r.arm.position[js], config.q[js], 2e-5) << "joint " << j + 1;
  }
}

TEST(YoubotCanDrives, JointVelocitySetpointsMoveEachJointTheCommandedWay) {
  EmulatedRobot robot;
  auto d = drives_on(robot);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  const CycleResults start = run_cycles(*d, 2);
  const std::array<double, 5> qd{0.1, -0.1, 0.2, -0.2, 0.3};
  CycleResults moving = run_cycles(*d, 125, qd);  // 0.5 s
  EXPECT_EQ(moving.arm_write, IoResult::ok);
  // Measured joint velocity at the end of the move (the drives' ramps are long over: joint 1
  // reaches 0.1 rad/s = 149 motor rpm within 75 ms at 2000 rpm/s).
  for (int j = 0; j < 5; ++j) {
    const auto js = static_cast<std::size_t>(j);
    EXPECT_NEAR(moving.arm.velocity[js], qd[js], 0.02 + 0.1 * std::abs(qd[js])) << j + 1;
  }
  const CycleResults stopped = run_cycles(*d, 50);  // 0.2 s at zero
  robot.stop();
  for (int j = 0; j < 5; ++j) {
    const auto js = static_cast<std::size_t>(j);
    const double moved = stopped.arm.position[js] - start.arm.position[js];
    EXPECT_GT(moved * qd[js], 0.0) << "joint " << j + 1 << " moved the wrong way";
    // 0.5 s at qd less the ramps: at most qd * 0.5, at least qd * 0.4.
    EXPECT_LT(std::abs(moved), std::abs(qd[js]) * 0.5 + 0.01) << j + 1;
    EXPECT_GT(std::abs(moved), std::abs(qd[js]) * 0.4) << j + 1;
    const std::int32_t ticks =
        robot.emulator().motor(hal::youbot::kArmJointModuleIds[js]).position_ticks();
    EXPECT_NEAR(stopped.arm.position[js], yd_joint_angle(j, ticks), 1e-12) << j + 1;
    EXPECT_EQ(robot.emulator().motor(hal::youbot::kArmJointModuleIds[js]).velocity(), 0.0);
  }
}

TEST(YoubotCanDrives, BaseTwistDrivesTheWheelsAndOdometryFollowsThem) {
  EmulatedRobot robot2;
  auto d2 = drives_on(robot2);
  ASSERT_EQ(d2->base().enable(true), IoResult::ok);
  const CycleResults before = run_cycles(*d2, 2);
  const control::BaseTwist twist(0.1, 0.05, 0.2);
  // The twist over the last 0.2 s of the move, from the odometry poses and stamps: one cycle's
  // finite difference carries the read's timing jitter (12 % at 0.5 ms of a 4 ms cycle, seen
  // under ASan on a loaded machine), the mean over 50 cycles a fiftieth of it.
  hal::BaseFeedback at_200{};
  int k = 0;
  const CycleResults moving = run_cycles(*d2, 250, {}, twist, [&](const CycleResults& c) {
    if (++k == 200) {
      at_200 = c.base;
    }
  });  // 1 s
  const double dt = 1e-9 * static_cast<double>(moving.base.stamp_ns - at_200.stamp_ns);
  ASSERT_GT(dt, 0.1);
  const double heading = 0.5 * (at_200.theta + moving.base.theta);
  const Eigen::Vector2d v_body =
      Eigen::Rotation2Dd(-heading) *
      Eigen::Vector2d(moving.base.x - at_200.x, moving.base.y - at_200.y) / dt;
  EXPECT_NEAR(v_body.x(), 0.1, 0.01);
  EXPECT_NEAR(v_body.y(), 0.05, 0.01);
  EXPECT_NEAR((moving.base.theta - at_200.theta) / dt, 0.2, 0.02);
  // And the driver's own one-cycle twist is the same motion, within its jitter.
  EXPECT_NEAR(moving.base.vx, 0.1, 0.03);
  EXPECT_NEAR(moving.base.wz, 0.2, 0.06);
  // The fastest wheel (RF) turns at 1180 motor rpm: 0.59 s of ramp to 0 at 2000 rpm/s.
  const CycleResults after = run_cycles(*d2, 250);
  robot2.stop();
  // Heading is linear in the wheel angles, so the odometry's is exact whatever the path (checked
  // on the angles the driver read, which the loop above checked against the emulator's):
  // theta = r / (4 (lx + ly)) * sum of the wheel increments (youbot_driver L113-119).
  const control::MecanumModel& m = setup().model.base;
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    const auto is = static_cast<std::size_t>(i);
    const std::int32_t ticks =
        robot2.emulator().motor(hal::youbot::kWheelModuleIds[is]).position_ticks();
    double angle = ticks / 4000.0 * (364.0 / 9405.0) * 2.0 * kPi;
    // One wheel tick is 6.1e-5 rad; the emulator's wheel may creep one more by the time it stops.
    EXPECT_NEAR(after.base.wheel_angle[is], angle, 1.5 * kWheelTick) << "wheel " << i;
    angle = after.base.wheel_angle[is];
    sum += angle - before.base.wheel_angle[is];
  }
  EXPECT_NEAR(after.base.theta - before.base.theta, m.wheel_radius / (4 * (m.lx + m.ly)) * sum,
              1e-9);
  // About 1 s of the twist (the ramps shorten it slightly): an arc of 0.2 rad.
  EXPECT_NEAR(after.base.theta, 0.2, 0.03);
  EXPECT_NEAR(after.base.x, 0.1 * std::sin(0.2) / 0.2 - 0.05 * (1 - std::cos(0.2)) / 0.2, 0.015);
  EXPECT_NEAR(after.base.y, 0.1 * (1 - std::cos(0.2)) / 0.2 + 0.05 * std::sin(0.2) / 0.2, 0.015);
}

TEST(YoubotCanDrives, MissingRepliesAreCountedAndTheFeedbackMarkedStale) {
  EmulatedRobot robot(sim::EmulatorConfig::two_buses(),
                      {EmulatorFault{EmulatorFaultKind::no_reply, 7, 0, kSecond / 5}});
  auto d = drives_on(robot);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  std::vector<IoResult> arm;
  std::vector<std::uint32_t> consecutive;
  run_cycles(*d, 100, {}, control::BaseTwist::Zero(), [&](const CycleResults& r) {
    arm.push_back(r.arm_read);
    consecutive.push_back(d->arm().status().missed_replies);
    if (r.arm_read != IoResult::ok) {
      EXPECT_EQ(r.arm_read, IoResult::stale);
      EXPECT_FALSE(r.arm.fresh);
    }
  });
  // Before 0.2 s (50 cycles) the arm answers (a scheduling hiccup may cost a cycle); from
  // ~0.21 s on module 7 never does.
  EXPECT_GE(std::count(arm.begin(), arm.begin() + 40, IoResult::ok), 35);
  EXPECT_EQ(std::count(arm.begin() + 60, arm.end(), IoResult::stale), 40);
  EXPECT_GE(consecutive.back(), 40u) << "counted consecutively";
  EXPECT_GE(d->arm().status().total_missed_replies, 40u);
  EXPECT_GE(d->exchange_counters(0).no_reply, 40u);
}

TEST(YoubotCanDrives, LateRepliesMissTheDeadlineAndAreDiscardedAsStale) {
  EmulatedRobot robot(sim::EmulatorConfig::two_buses(),
                      {EmulatorFault{EmulatorFaultKind::late_reply, 9, 0, kSecond / 5, 2'500'000}});
  auto d = drives_on(robot, 0.004, 0.0015);  // the configured deadline: the subject here
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  const CycleResults r = run_cycles(*d, 100);
  EXPECT_EQ(r.arm_read, IoResult::stale) << "2.5 ms late > the 1.5 ms reply deadline";
  const hal::tmcl::ExchangeCounters& c = d->exchange_counters(0);
  EXPECT_GT(c.stale + c.command_mismatch, 10u) << "late replies are never taken as answers";
  EXPECT_GT(c.no_reply, 10u);
  // What was accepted is still right: joint 5 has not moved.
  EXPECT_NEAR(r.arm.position[4], sim::kDefaultArmPose[4], 2e-5);
}

TEST(YoubotCanDrives, AnErrorFlagLatchesAFaultStopsTheDrivesAndResetClearsIt) {
  EmulatorFault over_temperature{EmulatorFaultKind::flags, 3, 0, kSecond / 5};
  over_temperature.bits = hal::tmcl::flag::kOverTemperature;
  EmulatedRobot robot(sim::EmulatorConfig::two_buses(), {over_temperature});
  auto d = drives_on(robot);
  ASSERT_EQ(d->base().enable(true), IoResult::ok);
  // 0.2 s to the fault, up to 8 cycles to the rotating status read of wheel LB, and 0.26 s of the
  // drives' own ramp to a stop (518 motor rpm at 2000 rpm/s).
  const CycleResults r = run_cycles(*d, 150, {}, control::BaseTwist(0.1, 0, 0));
  EXPECT_EQ(r.base_read, IoResult::fault);
  EXPECT_EQ(r.base_write, IoResult::fault);
  EXPECT_EQ(d->base().status().faults, hal::kFaultOverTemperature);
  EXPECT_EQ(r.arm_read, IoResult::ok) << "the arm is not affected";
  // Stopped: every wheel's measured speed is back to zero.
  for (double w : r.base.wheel_velocity) {
    EXPECT_EQ(w, 0.0);
  }
  EXPECT_EQ(d->base().reset_faults(), IoResult::ok) << "a one-shot flag clears with SAP 158";
  EXPECT_EQ(d->base().status().faults, hal::kFaultNone);
  const CycleResults again = run_cycles(*d, 100, {}, control::BaseTwist(0.1, 0, 0));
  EXPECT_EQ(again.base_write, IoResult::ok);
  EXPECT_GT(again.base.vx, 0.05);
}

TEST(YoubotCanDrives, AHeldFlagSurvivesTheReset) {
  EmulatorFault hall{EmulatorFaultKind::flags, 6, 0, 0};
  hall.bits = hal::tmcl::flag::kHallError;
  hall.hold = true;
  EmulatedRobot robot(sim::EmulatorConfig::two_buses(), {hall});
  auto d = drives_on(robot);
  EXPECT_EQ(d->arm().status().faults, hal::kFaultHall) << "flags found at init latch";
  EXPECT_EQ(d->arm().enable(true), IoResult::fault);
  EXPECT_EQ(d->arm().reset_faults(), IoResult::fault);
  EXPECT_EQ(d->arm().status().faults, hal::kFaultHall);
}

TEST(YoubotCanDrives, BusOffIsAFaultUntilTheBusRestartsAndTheFaultIsReset) {
  EmulatorFault off{EmulatorFaultKind::bus_off, 0, 0, kSecond / 5};
  off.restart_after_ns = kSecond / 5;
  EmulatedRobot robot(sim::EmulatorConfig::two_buses(), {off});
  auto d = drives_on(robot);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  const CycleResults r = run_cycles(*d, 75);  // 0.3 s: in the bus-off window
  EXPECT_EQ(r.arm_read, IoResult::comm_error);
  EXPECT_NE(d->arm().status().faults & hal::kFaultBus, 0u);
  EXPECT_EQ(d->bus_counters(0).bus_off_events, 1u);
  EXPECT_EQ(r.base_read, IoResult::ok);
  run_cycles(*d, 75);  // past the restart
  EXPECT_EQ(d->bus_counters(0).restarts, 1u);
  EXPECT_EQ(d->arm().reset_faults(), IoResult::ok);
  EXPECT_EQ(run_cycles(*d, 5).arm_read, IoResult::ok);
}

TEST(YoubotCanDrives, GarbageIsRejectedAndNeverTakenForFeedback) {
  EmulatorFault garbage{EmulatorFaultKind::garbage, 8, 0, 0};
  garbage.probability = 0.2;
  EmulatedRobot robot(sim::EmulatorConfig::two_buses(), {garbage});
  auto d = drives_on(robot);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  run_cycles(*d, 200, {}, control::BaseTwist::Zero(), [](const CycleResults& r) {
    if (r.arm.fresh) {
      EXPECT_NEAR(r.arm.position[3], sim::kDefaultArmPose[3], 2e-5) << "a garbage value got in";
    }
  });
  EXPECT_GT(d->exchange_counters(0).rejected(), 10u);
}

TEST(YoubotCanDrives, TheDrivesStopThemselvesWhenTheSetpointsStop) {
  EmulatedRobot robot;
  auto d = drives_on(robot, 0.004, 0.0035, 0.1);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  run_cycles(*d, 50, {0.2, 0, 0, 0, 0});
  // GP 90 = 100 ms of silence, then the drive's ramp from 298 motor rpm: 150 ms.
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  robot.stop();
  EXPECT_NE(robot.emulator().status_flags(5) & hal::tmcl::flag::kCommTimeout, 0u);
  EXPECT_EQ(robot.emulator().motor(5).target_velocity_rpm(), 0) << "stopping by itself";
  EXPECT_GE(robot.emulator().counters(5).watchdog_trips, 1u);
}

TEST(YoubotCanDrives, ATimedOutDriveIsAFaultUntilReset) {
  EmulatedRobot robot;
  auto d = drives_on(robot, 0.004, 0.0035, 0.1);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  run_cycles(*d, 10);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  const CycleResults r = run_cycles(*d, 15);  // the rotating status read reaches every drive
  EXPECT_EQ(r.arm_read, IoResult::fault);
  EXPECT_NE(d->arm().status().faults & hal::kFaultCommTimeout, 0u);
  EXPECT_EQ(d->arm().reset_faults(), IoResult::ok);
  EXPECT_EQ(run_cycles(*d, 15).arm_read, IoResult::ok);
}

TEST(YoubotCanDrives, CalibrationDrivesToTheStopsAndZeroesTheEncoders) {
  sim::EmulatorConfig config = sim::EmulatorConfig::two_buses();
  config.q = {0.04, 0.04, -0.04, 0.04, 0.15};  // near the stops: a test-length travel
  config.calibrated = false;
  EmulatedRobot robot(config);
  auto d = drives_on(robot);
  std::vector<std::string> lines;
  const auto result =
      d->arm().calibrate(10.0, [&](const std::string& line) { lines.push_back(line); });
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_GE(lines.size(), 10u) << "a line per joint when it starts and when it stops";
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  const CycleResults r = run_cycles(*d, 3);
  robot.stop();
  for (int j = 0; j < 5; ++j) {
    const auto js = static_cast<std::size_t>(j);
    EXPECT_NEAR(r.arm.position[js], 0.0, 1e-4) << "joint " << j + 1 << " reads 0 at its stop";
    EXPECT_NEAR(result.travel[js], std::abs(config.q[js]), 0.01) << j + 1;
    EXPECT_EQ(robot.emulator().calibrated_flag(hal::youbot::kArmJointModuleIds[js]), 1);
  }
}

TEST(YoubotCanDrives, GripperMovesBothBars) {
  EmulatedRobot robot;
  auto d = drives_on(robot);
  EXPECT_EQ(d->arm().move_gripper(0.02), "");
  EXPECT_NE(d->arm().move_gripper(0.05), "") << "beyond 2 x 0.0115 m";
  robot.stop();
  for (std::uint8_t motor = 0; motor < 2; ++motor) {
    EXPECT_EQ(robot.emulator().motor(hal::youbot::kGripperModuleId, motor).target_position_ticks(),
              57391)
        << "0.01 m of 0.0115 m = 57391 of 66000 counts";
  }
}

TEST(YoubotCanDrives, ThePeriodMustFitTheBuses) {
  EmulatedRobot robot;
  try {
    drives_on(robot, 0.002);
    FAIL() << "500 Hz must be refused: 137.5 % load on the arm bus";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("137.5 %"), std::string::npos) << e.what();
  }
  EmulatedRobot shared(sim::EmulatorConfig::one_bus(), {}, true);
  EXPECT_THROW(drives_on(shared, 0.004), ConfigError) << "40 frames on one bus: 125 %";
  auto d = drives_on(shared, 0.008);  // 62.5 %
  EXPECT_EQ(d->bus_count(), 1);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  ASSERT_EQ(d->base().enable(true), IoResult::ok);
  // At the period the budget was checked for (8 ms, 40 frames on the one bus), every cycle's
  // reads are fresh: the arm's and the base's requests share the exchange's slots (this once ran
  // out of slots every third cycle, both reads stale, with nothing counted as lost).
  int ok_cycles = 0;
  const CycleResults r = run_cycles(
      *d, 20, {0.1, 0, 0, 0, 0}, control::BaseTwist(0.1, 0, 0),
      [&](const CycleResults& c) {
        ok_cycles += c.arm_read == IoResult::ok && c.base_read == IoResult::ok ? 1 : 0;
      },
      std::chrono::milliseconds(8));
  EXPECT_EQ(ok_cycles, 20);
  EXPECT_EQ(r.arm_read, IoResult::ok);
  EXPECT_EQ(r.base_read, IoResult::ok);
  EXPECT_EQ(d->exchange_counters(0).rejected(), 0u);
  EXPECT_EQ(d->exchange_counters(0).no_reply, 0u);
}

TEST(YoubotCanDrives, NonFiniteSetpointsAreRejectedAndNothingIsSent) {
  EmulatedRobot robot;
  auto d = drives_on(robot);
  ASSERT_EQ(d->arm().enable(true), IoResult::ok);
  ASSERT_EQ(d->base().enable(true), IoResult::ok);
  const std::uint64_t sent = d->bus_counters(0).tx_frames;
  EXPECT_EQ(d->arm().write_velocity({0, std::nan(""), 0, 0, 0}), IoResult::rejected);
  EXPECT_EQ(d->bus_counters(0).tx_frames, sent);
  EXPECT_EQ(d->base().write_twist(0, INFINITY, 0), IoResult::rejected);
}

}  // namespace
}  // namespace orbit::fw
