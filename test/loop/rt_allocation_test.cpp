// No heap after start (DESIGN §3, issue 5): the RT thread's loop makes no allocator call over
// 100 000 cycles against the simulator, on the lockstep clock and on the real clock with the
// deployed thread structure (input thread, telemetry thread writing the log, RT thread), and
// the real-clock loop takes no page fault.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <new>
#include <optional>

#include "orbit/fw/config.hpp"
#include "orbit/fw/realtime.hpp"
#include "orbit/fw/realtime_run.hpp"
#include "orbit/fw/rt_loop.hpp"
#include "orbit/fw/scenario.hpp"
#include "orbit/fw/scenario_run.hpp"
#include "orbit/fw/sim_setup.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace orbit::fw {
namespace {

#ifndef ORBIT_RT_ALLOCATION_CYCLES
#define ORBIT_RT_ALLOCATION_CYCLES 100000
#endif
constexpr std::int64_t kCycles = ORBIT_RT_ALLOCATION_CYCLES;

struct World {
  OrbitdConfig cfg;
  control::RobotModel model;
  Scenario sc;
};

World world() {
  const std::string dir = ORBIT_SOURCE_DIR;
  World s;
  s.cfg = load_config(dir + "/config/orbitd.yaml");
  s.model = robot_model_from_config(s.cfg);
  // The full-circle orbit: base, arm, obstacle rows and the QP all busy.
  s.sc = load_scenario(dir + "/config/scenarios/orbit_full_circle.yaml");
  return s;
}

TEST(RtAllocation, LockstepLoopMakesNoHeapCallIn100000Cycles) {
  ASSERT_STRNE(test::allocation_counting_mechanism(), "none");
  World s = world();
  s.sc.duration = 1.1 * static_cast<double>(kCycles) * s.sc.period;  // the profile then holds still
  LockstepRig rig(s.cfg, s.model, s.sc);
  // Filled and then dropping: both paths of try_push run. 1 MB: not on the stack.
  auto ring = std::make_unique<TelemetryRing>();
  rig.cycle().set_telemetry(ring.get());
  auto stats = std::make_unique<LoopStats>();
  RtLoop loop(rig.cycle(), rig.clock(), *stats, {rig.period_ns(), kCycles});
  long calls = 0;
  {
    test::AllocationCounter counter;
    loop.run();
    calls = counter.allocations() + counter.deallocations();
  }
  EXPECT_EQ(calls, 0);
  EXPECT_GE(stats->cycles, kCycles);
  EXPECT_GT(ring->dropped(), 0u);
}

// Counts on the RT thread between its first and last cycle.
class CountingObserver final : public RtThreadObserver {
 public:
  void loop_starting() noexcept override { counter_.emplace(); }
  void loop_finished() noexcept override {
    calls_ = counter_->allocations() + counter_->deallocations();
    counter_.reset();
  }
  long calls() const noexcept { return calls_; }

 private:
  std::optional<test::AllocationCounter> counter_;
  long calls_ = -1;
};

bool privileged_for_realtime(const OrbitdConfig& cfg) {
  return missing_realtime_privileges(read_realtime_privileges(), cfg.loop.rt_priority).empty();
}

TEST(RtAllocation, RealClockRunMakesNoHeapCallAndNoPageFaultIn100000Cycles) {
  World s = world();
  // 0.5 ms: 100 000 cycles in 50 s. The controller's limits scale with the period as they would
  // on the robot (acceleration window = a · T).
  s.sc.period = 0.0005;
  RealtimeRunOptions opt;
  opt.realtime = privileged_for_realtime(s.cfg);
  opt.duration_s = static_cast<double>(kCycles) * s.sc.period;
  const std::string log = testing::TempDir() + "rt_allocation.csv";
  opt.log_path = log;
  opt.quiet = true;
  CountingObserver observer;
  opt.observer = &observer;
  const RealtimeRunResult r = run_realtime_sim(s.cfg, s.model, s.sc, opt);
  EXPECT_EQ(observer.calls(), 0);
#ifndef ORBIT_SANITIZED
  EXPECT_GE(r.stats->cycles, kCycles * 9 / 10) << "overruns skip releases, not many";
#endif
  EXPECT_GT(r.log_rows, 0);
  std::remove(log.c_str());
#ifdef ORBIT_SANITIZED
  GTEST_SKIP() << "sanitizer build: allocations checked; its runtime maps shadow memory lazily, "
                  "so page faults are counted in the normal build only";
#endif
  if (!opt.realtime) {
    GTEST_SKIP() << "no real-time privileges here (not root, no CAP_SYS_NICE/CAP_IPC_LOCK): "
                    "allocations checked, page faults need mlockall";
  }
  EXPECT_EQ(r.stats->minor_faults, 0);
  EXPECT_EQ(r.stats->major_faults, 0);
}

}  // namespace
}  // namespace orbit::fw
