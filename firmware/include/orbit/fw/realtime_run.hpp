// orbitd's real-clock run on the simulator: the deployed thread structure with the simulator
// behind the HAL (DESIGN §1).
//   RT thread        SCHED_FIFO, pinned, memory locked: RtLoop → Cycle, every period
//   input thread     the operator: the scenario's profiles, the operator link (--input udp:)
//                    or a gamepad (--input joystick:), published into the command Mailbox
//   telemetry thread TelemetryRing → CSV run log
//   main thread      signals (SIGINT/SIGTERM: controlled stop), systemd notify and watchdog,
//                    the timing report at the end
// Init (everything that allocates) happens before the RT thread starts its loop.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "orbit/control/robot_model.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/input_thread.hpp"
#include "orbit/fw/loop_stats.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/supervisor.hpp"
#include "orbit/fw/timing_report.hpp"
#include "orbit/hal/arm.hpp"
#include "orbit/hal/base.hpp"
#include "orbit/hal/object_point_sensor.hpp"
#include "orbit/hal/range_sensor.hpp"

namespace orbit::fw {

// The RT setup failed (missing privilege, CPU not available): the message says which and how to
// fix it. orbitd exits 1 with it.
class RealtimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Called on the RT thread right before its first cycle and right after its last: what runs in
// between is the loop and nothing else. The no-allocation test counts heap calls there.
class RtThreadObserver {
 public:
  virtual ~RtThreadObserver() = default;
  virtual void loop_starting() noexcept = 0;
  virtual void loop_finished() noexcept = 0;
};

struct RealtimeRunOptions {
  bool realtime = true;      // false (--no-rt): SCHED_OTHER, no memory locking
  double duration_s = 0.0;   // > 0: stop after this long (the operator profiles repeat)
                             // 0: the scenario's duration
  std::string log_path;      // CSV run log from the telemetry thread; empty: none
  std::string command_line;  // for the report
  bool quiet = false;        // no progress lines on stdout
  RtThreadObserver* observer = nullptr;
  // --hal can: the real arm and base (the simulator then only carries the scene and the range
  // sensors, following the drives); both null: the simulated drives.
  hal::Arm* arm = nullptr;
  hal::Base* base = nullptr;
  // --scanner scip:… / --wrist depthd:…: the real range sensors (null: the simulator's).
  hal::RangeSensor* scanner = nullptr;
  hal::ObjectPointSensor* wrist = nullptr;
  // --input udp:… / joystick:…: the operator's input thread (null: the scenario's profiles). With
  // it, duration_s = 0 means until SIGINT/SIGTERM.
  InputFactory make_input;
};

struct RealtimeRunResult {
  TimingSetup setup;
  std::unique_ptr<LoopStats> stats;  // big: on the heap
  SupervisorState final_state = SupervisorState::boot;
  std::uint32_t fault_causes = 0;
  std::uint64_t telemetry_dropped = 0;  // records the full ring dropped
  std::int64_t log_rows = 0;
  std::string input_summary;  // the input thread's counters
  bool stopped_by_signal = false;
  int signal = 0;
};

// Runs until the duration has passed or SIGINT/SIGTERM arrived, then stops the robot under
// control (braking at the acceleration limits) and returns. Throws ConfigError for a scenario
// the robot cannot run and RealtimeError when the RT setup fails.
RealtimeRunResult run_realtime_sim(const OrbitdConfig& cfg, const control::RobotModel& model,
                                   const Scenario& scenario, const RealtimeRunOptions& options);

}  // namespace orbit::fw
