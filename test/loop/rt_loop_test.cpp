// RtLoop on the lockstep clock, where every time is exact: releases on the grid, an overrun
// counted and re-anchored without a burst of catch-up cycles, K overruns in a row → FAULT, and a
// stop request carried out as a braking stop at the acceleration limits.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include "orbit/control/mecanum.hpp"
#include "orbit/fw/config.hpp"
#include "orbit/fw/rt_loop.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sim_setup.hpp"

namespace orbit::fw {
namespace {

struct World {
  OrbitdConfig cfg;
  control::RobotModel model;
  Scenario sc;
};

World world(const std::string& scenario) {
  const std::string dir = ORBIT_SOURCE_DIR;
  World s;
  s.cfg = load_config(dir + "/config/orbitd.yaml");
  s.model = robot_model_from_config(s.cfg);
  s.sc = load_scenario(dir + "/config/scenarios/" + scenario + ".yaml");
  return s;
}

// The telemetry ring's consumer for a test: every record, in order, on its own thread (the ring
// holds 1024, a run has thousands).
class Collector {
 public:
  explicit Collector(TelemetryRing& ring) : ring_(ring) {
    records_.reserve(40'000);
    thread_ = std::thread([this] {
      while (!stop_.load()) {
        drain();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      drain();
    });
  }
  ~Collector() { finish(); }
  const std::vector<CycleRecord>& finish() {
    stop_.store(true);
    if (thread_.joinable()) {
      thread_.join();
    }
    return records_;
  }

 private:
  void drain() {
    CycleRecord r;
    while (ring_.try_pop(r)) {
      records_.push_back(r);
    }
  }
  TelemetryRing& ring_;
  std::vector<CycleRecord> records_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

constexpr std::int64_t kPeriod = 4'000'000;  // ns: all scenarios here run at 250 Hz

// Paper case 1 in lockstep with every cycle's record collected: first some cycles stepped by
// hand, then an RtLoop run until its stop request has been carried out.
struct RecordedRun {
  World w = world("paper_case1");
  LockstepRig rig{w.cfg, w.model, w.sc};
  std::unique_ptr<TelemetryRing> ring =
      std::make_unique<TelemetryRing>();  // 1 MB: not on the stack
  Collector collector{*ring};
  std::unique_ptr<LoopStats> stats = std::make_unique<LoopStats>();

  RecordedRun() { rig.cycle().set_telemetry(ring.get()); }
  void step_by_hand(std::int64_t cycles) {
    for (std::int64_t k = 0; k < cycles; ++k) {
      rig.step(k);
    }
  }
  const std::vector<CycleRecord>& loop_until_stopped(std::int64_t stop_after_cycles) {
    RtLoop loop(rig.cycle(), rig.clock(), *stats, {kPeriod, stop_after_cycles});
    loop.run();
    EXPECT_TRUE(loop.finished());
    EXPECT_EQ(loop.heartbeat(), stats->cycles);
    return collector.finish();
  }
};

TEST(RtLoop, ReleasesOnTheGridWithoutLatencyInLockstep) {
  RecordedRun run;
  ASSERT_EQ(run.rig.period_ns(), kPeriod);
  const std::int64_t t0 = run.rig.clock().now_ns();
  run.loop_until_stopped(1000);
  const LoopStats* stats = run.stats.get();
  EXPECT_GE(stats->cycles, 1000);
  EXPECT_EQ(stats->overruns, 0);
  EXPECT_EQ(stats->skipped_releases, 0);
  EXPECT_EQ(stats->wake_latency.max(), 0);
  EXPECT_EQ(stats->period_jitter.max(), 0);
  // The last cycle's release is exactly cycles periods after the start.
  EXPECT_EQ(run.rig.cycle().record().t_ns, t0 + stats->cycles * kPeriod);
}

TEST(RtLoop, OverrunIsCountedAndReanchoredWithoutCatchUp) {
  RecordedRun run;
  // One slow bus reply of 2.5 periods in the loop's first cycle: the read starts at the release,
  // so the work ends 2.5 T after it; releases +T and +2T have passed by then.
  run.step_by_hand(500);
  run.rig.arm().delay_replies(kPeriod * 5 / 2, 1, run.rig.clock());
  const std::vector<CycleRecord>& recs = run.loop_until_stopped(600);
  const LoopStats* stats = run.stats.get();
  EXPECT_EQ(stats->overruns, 1);
  EXPECT_EQ(stats->longest_overrun_streak, 1);
  EXPECT_EQ(stats->skipped_releases, 2);
  // No burst: consecutive releases are never closer than one period; exactly one gap of 3 T.
  int gaps = 0;
  for (std::size_t i = 500 + 1; i < recs.size(); ++i) {
    const std::int64_t dt = recs[i].t_ns - recs[i - 1].t_ns;
    ASSERT_GE(dt, kPeriod) << "cycle " << recs[i].cycle;
    if (dt != kPeriod) {
      EXPECT_EQ(dt, 3 * kPeriod);
      ++gaps;
    }
  }
  EXPECT_EQ(gaps, 1);
  // One overrun is no fault: the supervisor kept orbiting until the stop request.
  for (std::size_t i = 500; i < 500 + 590 && i < recs.size(); ++i) {
    ASSERT_EQ(recs[i].supervisor_state, SupervisorState::teleop_orbit) << "cycle " << i;
  }
}

// K = loop.overrun_fault_count overruns in a row: FAULT, in the cycle after the K-th (the
// streak a cycle sees is the one up to the previous cycle); K − 1 are only counted.
std::vector<CycleRecord> run_with_overruns(int overruns, std::int64_t& fault_cycle) {
  RecordedRun run;
  run.step_by_hand(1000);
  run.rig.arm().delay_replies(kPeriod * 3 / 2, overruns, run.rig.clock());
  std::vector<CycleRecord> recs = run.loop_until_stopped(300);
  EXPECT_EQ(run.stats->overruns, overruns);
  EXPECT_EQ(run.stats->longest_overrun_streak, overruns);
  fault_cycle = -1;
  for (const CycleRecord& r : recs) {
    if (r.supervisor_state == SupervisorState::fault) {
      fault_cycle = r.cycle;
      break;
    }
  }
  return recs;
}

TEST(RtLoop, OverrunsBelowTheThresholdAreOnlyCounted) {
  const OrbitdConfig cfg = load_config(std::string(ORBIT_SOURCE_DIR) + "/config/orbitd.yaml");
  std::int64_t fault_cycle = 0;
  const auto recs = run_with_overruns(cfg.loop.overrun_fault_count - 1, fault_cycle);
  EXPECT_EQ(fault_cycle, -1);
  EXPECT_EQ(recs.back().supervisor_state, SupervisorState::idle);  // the stop request, not a fault
}

TEST(RtLoop, OverrunsInARowFaultAndZeroTheCommand) {
  const OrbitdConfig cfg = load_config(std::string(ORBIT_SOURCE_DIR) + "/config/orbitd.yaml");
  const int k = cfg.loop.overrun_fault_count;
  std::int64_t fault_cycle = 0;
  const auto recs = run_with_overruns(k, fault_cycle);
  ASSERT_GE(fault_cycle, 0);
  // Cycles 1000 … 1000 + k − 1 overran; cycle 1000 + k saw a streak of k.
  EXPECT_EQ(fault_cycle, 1000 + k);
  for (const CycleRecord& r : recs) {
    if (r.cycle < fault_cycle) {
      EXPECT_NE(r.supervisor_state, SupervisorState::fault) << "cycle " << r.cycle;
      continue;
    }
    EXPECT_EQ(r.supervisor_state, SupervisorState::fault) << "latched, cycle " << r.cycle;
    EXPECT_NE(r.fault_causes & kCauseOverruns, 0u);
    EXPECT_TRUE((r.u.array() == 0.0).all()) << "cycle " << r.cycle;
  }
}

TEST(RtLoop, StopRequestBrakesWithinTheAccelerationLimitsThenEnds) {
  RecordedRun run;
  // Stop at t = 7 s, when the operator's sine has the camera moving at ~0.08 m/s.
  const std::int64_t stop_at = 1750;
  const std::vector<CycleRecord>& recs = run.loop_until_stopped(stop_at);
  ASSERT_GT(recs.size(), static_cast<std::size_t>(stop_at + 1));
  const control::ControllerParams& p = run.rig.params();
  const double T = p.period;
  const CycleRecord& before = recs[static_cast<std::size_t>(stop_at) - 1];
  ASSERT_GT(before.u.cwiseAbs().maxCoeff(), 0.02) << "the robot must be moving when stopped";
  for (std::size_t i = static_cast<std::size_t>(stop_at); i < recs.size(); ++i) {
    const control::ControlVector du = recs[i].u - recs[i - 1].u;
    for (int j = 0; j < control::kDofs; ++j) {
      const double a = j < control::kArmJoints ? p.arm_acceleration_limit(j)
                                               : p.base_acceleration_limit(j - control::kArmJoints);
      // 1e-12: the brake's scaling is exact up to rounding.
      ASSERT_LE(std::abs(du(j)), a * T + 1e-12) << "axis " << j << ", cycle " << i;
    }
    const control::WheelVector dw = control::mecanum_wheel_speeds(run.w.model.base, du.tail<3>());
    ASSERT_LE(dw.cwiseAbs().maxCoeff(), p.wheel_acceleration_limit * T + 1e-9) << "cycle " << i;
    EXPECT_NE(recs[i].stop_reasons & kStopRequested, 0u);
  }
  EXPECT_TRUE((recs.back().u.array() == 0.0).all());
  EXPECT_EQ(recs.back().supervisor_state, SupervisorState::idle);
  // Bounded: braking from |u| at the limits takes at most max_i |u_i| / (a_i T) + 1 cycles.
  EXPECT_LT(recs.size() - static_cast<std::size_t>(stop_at), 500u);
}

}  // namespace
}  // namespace orbit::fw
