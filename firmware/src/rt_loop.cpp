#include "orbit/fw/rt_loop.hpp"

namespace orbit::fw {

RtLoop::RtLoop(Cycle& cycle, hal::Clock& clock, LoopStats& stats,
               const RtLoopOptions& options) noexcept
    : cycle_(cycle), clock_(clock), stats_(stats), options_(options) {
  stats_.reset(options_.period_ns);
}

void RtLoop::run() noexcept {
  const std::int64_t period = options_.period_ns;
  RusageSnapshot usage_start;
  read_thread_rusage(usage_start);
  std::int64_t release = clock_.now_ns() + period;
  for (std::int64_t k = 0;; ++k) {
    const std::int64_t woke = clock_.sleep_until_ns(release);
    if (options_.stop_after_cycles > 0 && k >= options_.stop_after_cycles) {
      request_stop();
    }
    LoopStatus status;
    status.stop_requested = stop_.load(std::memory_order_acquire);
    status.overrun_streak = static_cast<int>(stats_.current_overrun_streak);
    status.wake_latency_ns = woke - release;
    cycle_.step(status);
    const std::int64_t end = clock_.now_ns();

    const bool overran = LoopStats::overrun_at(release, end, period);
    stats_.record_cycle(k, release, woke, end, cycle_.record().phase_ns, overran);
    if (overran) {
      // Releases release + period … release + passed · period went by during the work: they are
      // dropped, not caught up, and the next one is the first on the grid after `end`.
      const std::int64_t passed = (end - release) / period;  // >= 1 when overran
      stats_.skipped_releases += passed;
      release += (passed + 1) * period;
    } else {
      release += period;
    }
    overrun_streak_.store(static_cast<int>(stats_.current_overrun_streak),
                          std::memory_order_relaxed);
    heartbeat_.store(k + 1, std::memory_order_release);
    if (cycle_.stopped()) {
      break;
    }
  }
  RusageSnapshot usage_end;
  read_thread_rusage(usage_end);
  stats_.set_rusage(usage_start, usage_end);
  finished_.store(true, std::memory_order_release);
}

}  // namespace orbit::fw
