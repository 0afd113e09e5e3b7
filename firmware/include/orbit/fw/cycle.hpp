// One control cycle: sample → estimate → control → supervise → actuate → record (DESIGN §1).
// The devices, the clock and the operator source are injected, so the same code runs under the
// real-time loop and in lockstep against the simulator. step() is noexcept, allocation-free and
// bounded: it never sleeps (the caller releases it every period).
#pragma once

#include <array>
#include <cstdint>

#include "orbit/control/object_estimator.hpp"
#include "orbit/control/whole_body_controller.hpp"
#include "orbit/fw/mailbox.hpp"
#include "orbit/fw/obstacle_memory.hpp"
#include "orbit/fw/operator_input.hpp"
#include "orbit/fw/phase.hpp"
#include "orbit/fw/pose_history.hpp"
#include "orbit/fw/spsc_ring.hpp"
#include "orbit/fw/supervisor.hpp"
#include "orbit/hal/arm.hpp"
#include "orbit/hal/base.hpp"
#include "orbit/hal/clock.hpp"
#include "orbit/hal/object_point_sensor.hpp"
#include "orbit/hal/range_sensor.hpp"

namespace orbit::fw {

struct CycleDevices {
  hal::Arm& arm;
  hal::Base& base;
  hal::ObjectPointSensor& wrist;  // the object measurement per depth frame
  hal::RangeSensor& scanner;
  hal::Clock& clock;
  OperatorSource& operator_source;
};

// What the loop around the cycle knows and the cycle does not.
struct LoopStatus {
  bool stop_requested = false;       // SIGINT/SIGTERM arrived: stop, then the loop exits
  int overrun_streak = 0;            // overruns in a row up to the previous cycle
  std::int64_t wake_latency_ns = 0;  // how late this cycle's release was (telemetry)
};

// Everything one cycle did, for telemetry and the run log (SI units, radians).
struct CycleRecord {
  std::int64_t cycle = 0;
  std::int64_t t_ns = 0;  // release time of the cycle (the injected clock)
  std::array<std::int64_t, kPhaseCount> phase_ns{};  // execution time per phase
  control::RobotState state;
  OperatorInput command;
  control::ControlOutput control;  // the controller's output (before supervision)
  control::ControlVector u = control::ControlVector::Zero();  // what was sent to the drives
  std::uint32_t stop_reasons = kStopNone;                     // StopReason bits
  SupervisorState supervisor_state = SupervisorState::boot;   // after this cycle's decision
  std::uint32_t fault_causes = kCauseNone;                    // FaultCause bits latched in FAULT
  std::uint32_t drive_faults = 0;  // hal::DriveFault bits reported this cycle
  SupervisorCounters counters;
  LoopStatus loop;
  Eigen::Vector3d pivot_w = Eigen::Vector3d::Zero();
  double camera_altitude = 0.0;   // wrist camera origin above the floor, m
  double view_error = 0.0;        // optical axis vs line to the pivot, rad
  double roll_error = 0.0;        // e_z^w · e_y^e
  double r = 0.0;                 // camera origin to pivot, m
  int obstacle_count = 0;         // obstacle points offered to the controller
  bool object_confident = false;  // the newest depth frame gave a confident object point
  bool object_lost = true;        // the estimator's "object lost" (no confident frame for long)
  bool pivot_estimated = false;   // pivot_w is the estimator's (else the configured one)
};

// The records on their way from the RT thread to the telemetry thread: 1024 cycles (4 s at
// 250 Hz, about 1 MB) of slack for a writer held up by the disk; beyond that records are dropped
// and counted, never waited for.
using TelemetryRing = SpscRing<CycleRecord, 1024>;
// The newest record, for the operator link's status packets: a triple buffer, wait-free both
// sides; the status sender reads a few tens of times a second what the cycle publishes each one.
using StatusMailbox = Mailbox<CycleRecord>;

inline constexpr int kMaxKnownObstacles = 32;

struct CycleOptions {
  // Where the orbit pivot comes from: the wrist depth estimator (the robot), or pivot_w, an object
  // point the simulator knows, as V-REP did for the paper (paper reproductions, controller tests).
  // An operator's re-centre always switches to the estimator: the pivot is then what the camera
  // sees on its axis.
  bool pivot_from_estimator = true;
  Eigen::Vector3d pivot_w = Eigen::Vector3d::Zero();
  bool pivot_known = false;
  control::ObjectEstimatorConfig object_estimator;  // must have passed validate()
  double configuration_tolerance = 0.05;            // rad beyond a joint limit before q is refused
  // A static map of known obstacles (a scenario's scene, which the simulator knows), offered to
  // the controller every cycle ahead of the scanner's. Empty on the robot: there the scan memory
  // below remembers what the scanner saw.
  std::array<control::CircleObstacle, kMaxKnownObstacles> known_obstacles{};
  int known_obstacle_count = 0;
  // The scanner's obstacles: clustered, remembered in the world while out of view (the scanner
  // sees 240 degrees at the front), nearest to the footprint first. Must have passed validate().
  ObstacleMemoryConfig scan_memory;
  control::ConvexPolygon object_footprint;  // the object as an obstacle for the base
  SupervisorLimits supervisor;              // timeouts and fault thresholds (config timeouts)
};

class Cycle {
 public:
  Cycle(const control::RobotModel& model, const control::ControllerParams& params,
        CycleDevices devices, const CycleOptions& options) noexcept;
  Cycle(const Cycle&) = delete;
  Cycle& operator=(const Cycle&) = delete;

  // Enables the drives and reads the first feedback; the robot is taken to be at rest.
  // Returns false when a device refuses (then the cycle must not run).
  bool start() noexcept;
  // Commands zero velocity and disables the drives.
  void stop() noexcept;

  void step(const LoopStatus& loop = {}) noexcept;
  const CycleRecord& record() const noexcept { return record_; }
  control::WholeBodyController& controller() noexcept { return controller_; }
  const Supervisor& supervisor() const noexcept { return supervisor_; }
  // Phase 6 also pushes the record into ring (nullptr: none). Not owned; set before the loop runs.
  void set_telemetry(TelemetryRing* ring) noexcept { telemetry_ = ring; }
  // The newest record for the operator's status channel (latest only, never waited for).
  void set_status(StatusMailbox* mailbox) noexcept { status_ = mailbox; }
  // Times the operator re-picked the pivot (OperatorInput::recentre with a depth reading).
  std::int64_t recentres() const noexcept { return recentres_; }
  // True once a stop request has been carried out: the robot is at rest (IDLE) or in FAULT.
  bool stopped() const noexcept;

 private:
  void sample() noexcept;
  void estimate() noexcept;
  void control() noexcept;
  void recentre() noexcept;
  void supervise() noexcept;
  void actuate() noexcept;
  void fill_record() noexcept;
  void reset_drives() noexcept;

  const control::RobotModel& model_;
  const control::ControllerParams params_;
  CycleDevices dev_;
  CycleOptions options_;
  control::WholeBodyController controller_;

  hal::ArmFeedback arm_fb_;
  hal::BaseFeedback base_fb_;
  hal::RangeReading scan_;
  hal::ObjectPointReading wrist_;
  control::ObjectEstimator estimator_;
  PoseHistory camera_poses_;  // T_w_e per cycle, to place a depth frame at its own stamp
  bool arm_fresh_ = false;
  bool base_fresh_ = false;
  bool scan_fresh_ = false;
  bool configuration_ok_ = true;
  std::uint32_t drive_faults_ = 0;
  bool drive_reported_fault_ = false;
  std::int64_t last_usable_scan_ns_ = 0;
  std::int64_t last_usable_wrist_ns_ = 0;
  LoopStatus loop_;
  Supervisor supervisor_;
  ObstacleMemory scan_memory_;
  int scan_obstacle_count_ = 0;  // offered to the controller this cycle
  control::RobotState state_;
  control::ControlInput input_;
  control::ControlVector u_ = control::ControlVector::Zero();       // sent this cycle
  control::ControlVector u_prev_ = control::ControlVector::Zero();  // sent last cycle
  SupervisorDecision decision_;
  TelemetryRing* telemetry_ = nullptr;
  StatusMailbox* status_ = nullptr;
  bool wrist_fresh_ = false;
  std::int64_t recentre_requested_ns_ = -1;  // a pending re-centre: when asked (-1: none)
  std::int64_t recentres_ = 0;
  std::int64_t cycle_ = 0;
  CycleRecord record_;
};

}  // namespace orbit::fw
