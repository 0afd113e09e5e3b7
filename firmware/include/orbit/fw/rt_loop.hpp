// The periodic loop around the cycle: sleep to each release on an absolute schedule, run one
// cycle, measure it. Runs on whatever thread calls run() (orbitd's SCHED_FIFO thread, or a test's
// thread with a lockstep clock); the thread setup itself is in realtime.hpp.
//
// Overruns: a cycle whose work ends after the next release is an overrun. The loop does not run
// the missed releases back to back (a burst of catch-up cycles would send the drives a volley of
// stale setpoints); it re-anchors to the first release on the original grid after the cycle ended,
// counts the releases it dropped, and tells the supervisor how many overruns came in a row (K in
// a row → FAULT, DESIGN §5).
#pragma once

#include <atomic>
#include <cstdint>

#include "orbit/fw/cycle.hpp"
#include "orbit/fw/loop_stats.hpp"
#include "orbit/hal/clock.hpp"

namespace orbit::fw {

struct RtLoopOptions {
  std::int64_t period_ns = 4'000'000;
  // > 0: a stop is requested once this many cycles have run (timing runs, tests); the loop still
  // ends with the supervisor's controlled stop.
  std::int64_t stop_after_cycles = 0;
};

class RtLoop {
 public:
  // stats is reset here; it must outlive the loop. cycle.start() must have succeeded.
  RtLoop(Cycle& cycle, hal::Clock& clock, LoopStats& stats, const RtLoopOptions& options) noexcept;
  RtLoop(const RtLoop&) = delete;
  RtLoop& operator=(const RtLoop&) = delete;

  // Runs until a requested stop has been carried out (the robot at rest, or in FAULT). Bounded
  // after the request: braking at the acceleration limits reaches zero in finitely many cycles
  // and the request is never withdrawn. No heap, no exceptions, no system calls but the sleep,
  // the clock and getrusage once before the first and once after the last cycle.
  void run() noexcept;

  // Any thread, and async-signal-safe: one lock-free atomic store.
  void request_stop() noexcept { stop_.store(true, std::memory_order_release); }

  // Read by the watchdog thread (any thread).
  std::int64_t heartbeat() const noexcept { return heartbeat_.load(std::memory_order_acquire); }
  int overrun_streak() const noexcept { return overrun_streak_.load(std::memory_order_relaxed); }
  bool finished() const noexcept { return finished_.load(std::memory_order_acquire); }

  static_assert(std::atomic<bool>::is_always_lock_free &&
                    std::atomic<std::int64_t>::is_always_lock_free,
                "the stop flag is set from a signal handler and the heartbeat read without locks");

 private:
  Cycle& cycle_;
  hal::Clock& clock_;
  LoopStats& stats_;
  RtLoopOptions options_;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> heartbeat_{0};
  std::atomic<int> overrun_streak_{0};
  std::atomic<bool> finished_{false};
};

}  // namespace orbit::fw
