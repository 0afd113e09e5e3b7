// LoopStats: what the RT loop records about its own timing during a timing run (issue 5), written
// only by the RT thread and read by the main thread after the RT thread has been joined (the join
// is the synchronisation; nothing here is atomic).
//
// Per cycle the loop takes three CLOCK_MONOTONIC readings and six phase durations and calls
// record_cycle() once, after the cycle's work:
//
//   release_ns   the planned release (the TIMER_ABSTIME target of clock_nanosleep)
//   wake_ns      first clock reading after clock_nanosleep returned
//   end_ns       clock reading after the last phase (record)
//   phase_ns[i]  execution time of Phase i (phase.hpp)
//   overran      the loop's verdict: the work ended after the next release (end_ns > release_ns +
//                period), so the next release is missed or late; see overrun_at()
//
// record_cycle() does all the bookkeeping except: skipped_releases (the loop knows how many
// releases it dropped when it re-anchors; it adds them itself) and the thread's rusage (call
// set_rusage() with snapshots taken by read_thread_rusage() at loop start and loop end) and
// rt_allocations. Overrun counting and the overrun streak live here, because the streak is a
// property of consecutive record_cycle() calls.
//
// Size ≈ 10 histograms × 19 KB ≈ 190 KB: create it once at init (static or std::make_unique),
// never on the RT stack. reset() reuses it in place.
#pragma once

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>

#include "orbit/fw/latency_histogram.hpp"
#include "orbit/fw/phase.hpp"

namespace orbit::fw {

// getrusage(RUSAGE_THREAD) counters that matter for an RT thread.
struct RusageSnapshot {
  std::int64_t minor_faults = 0;
  std::int64_t major_faults = 0;
  std::int64_t voluntary_switches = 0;
  std::int64_t involuntary_switches = 0;
};

// Reads the calling thread's counters. A system call, no allocation: callable on the RT thread
// (once before the first cycle and once after the last). False if getrusage failed (snapshot zero).
inline bool read_thread_rusage(RusageSnapshot& out) noexcept {
  struct rusage ru {};
  if (getrusage(RUSAGE_THREAD, &ru) != 0) {
    out = RusageSnapshot{};
    return false;
  }
  out.minor_faults = ru.ru_minflt;
  out.major_faults = ru.ru_majflt;
  out.voluntary_switches = ru.ru_nvcsw;
  out.involuntary_switches = ru.ru_nivcsw;
  return true;
}

struct LoopStats {
  std::int64_t period_ns = 0;
  std::int64_t cycles = 0;  // record_cycle() calls
  // Actual wake-up − planned release; >= 0 with TIMER_ABSTIME (a negative reading is recorded as
  // 0).
  LatencyHistogram wake_latency;
  // |wake-to-wake interval − period|, from the 2nd cycle on. A release dropped by re-anchoring
  // makes that interval about two periods long, so it shows here as jitter of about one period:
  // what the drives see is a setpoint one period late.
  LatencyHistogram period_jitter;
  std::int64_t interval_min_ns = 0;  // wake-to-wake interval extremes (0 before the 2nd cycle)
  std::int64_t interval_max_ns = 0;
  LatencyHistogram response;  // planned release → end of the cycle's work (deadline: period_ns)
  std::array<LatencyHistogram, kPhaseCount> phase;  // execution time per Phase
  LatencyHistogram cycle_exec;                      // sum of the six phase times
  std::int64_t overruns = 0;                // cycles whose work ended after the next release
  std::int64_t longest_overrun_streak = 0;  // most overruns in a row
  std::int64_t skipped_releases = 0;        // releases dropped by re-anchoring (no catch-up burst)
  std::int64_t worst_wake_latency_ns = 0;
  std::int64_t worst_wake_cycle = -1;  // cycle number passed to record_cycle(); -1: none yet
  std::int64_t worst_response_ns = 0;
  std::int64_t worst_response_cycle = -1;
  // getrusage(RUSAGE_THREAD) of the RT thread, difference between loop start and loop end.
  std::int64_t minor_faults = 0;
  std::int64_t major_faults = 0;
  std::int64_t voluntary_switches = 0;
  std::int64_t involuntary_switches = 0;
  std::int64_t rt_allocations = -1;  // heap calls on the RT thread if counted (-1: not counted)

  // Bookkeeping between record_cycle() calls.
  std::int64_t last_wake_ns = 0;  // wake_ns of the previous call
  std::int64_t current_overrun_streak = 0;

  // The overrun criterion the loop should use for `overran` (same one the report describes).
  static constexpr bool overrun_at(std::int64_t release_ns, std::int64_t end_ns,
                                   std::int64_t period_ns) noexcept {
    return end_ns > release_ns + period_ns;
  }

  // Clears everything in place (no large temporary) and sets the period.
  void reset(std::int64_t period) noexcept {
    wake_latency.clear();
    period_jitter.clear();
    response.clear();
    for (auto& h : phase) {
      h.clear();
    }
    cycle_exec.clear();
    period_ns = period;
    cycles = 0;
    interval_min_ns = interval_max_ns = 0;
    overruns = longest_overrun_streak = skipped_releases = 0;
    worst_wake_latency_ns = worst_response_ns = 0;
    worst_wake_cycle = worst_response_cycle = -1;
    minor_faults = major_faults = voluntary_switches = involuntary_switches = 0;
    rt_allocations = -1;
    last_wake_ns = 0;
    current_overrun_streak = 0;
  }

  // One cycle, after its work. O(1) plus six histogram records; no heap, no system call.
  // The worst values are the first cycle that reached them (strictly greater replaces).
  void record_cycle(std::int64_t cycle, std::int64_t release_ns, std::int64_t wake_ns,
                    std::int64_t end_ns, const std::array<std::int64_t, kPhaseCount>& phase_ns,
                    bool overran) noexcept {
    // Clamped like the histograms do, so worst_* always equals the histogram's max().
    const std::int64_t latency = std::max<std::int64_t>(wake_ns - release_ns, 0);
    wake_latency.record(latency);
    if (cycle_is_worse(latency, worst_wake_latency_ns, worst_wake_cycle)) {
      worst_wake_latency_ns = latency;
      worst_wake_cycle = cycle;
    }

    if (cycles > 0) {
      const std::int64_t interval = wake_ns - last_wake_ns;
      period_jitter.record(std::llabs(interval - period_ns));
      if (cycles == 1) {
        interval_min_ns = interval_max_ns = interval;
      } else {
        interval_min_ns = interval < interval_min_ns ? interval : interval_min_ns;
        interval_max_ns = interval > interval_max_ns ? interval : interval_max_ns;
      }
    }
    last_wake_ns = wake_ns;

    const std::int64_t resp = std::max<std::int64_t>(end_ns - release_ns, 0);
    response.record(resp);
    if (cycle_is_worse(resp, worst_response_ns, worst_response_cycle)) {
      worst_response_ns = resp;
      worst_response_cycle = cycle;
    }

    std::int64_t total = 0;
    for (int i = 0; i < kPhaseCount; ++i) {
      const std::int64_t t = phase_ns[static_cast<std::size_t>(i)];
      phase[static_cast<std::size_t>(i)].record(t);
      total += t < 0 ? 0 : t;
    }
    cycle_exec.record(total);

    if (overran) {
      ++overruns;
      ++current_overrun_streak;
      if (current_overrun_streak > longest_overrun_streak) {
        longest_overrun_streak = current_overrun_streak;
      }
    } else {
      current_overrun_streak = 0;
    }
    ++cycles;
  }

  const LatencyHistogram& phase_hist(Phase p) const noexcept {
    return phase[static_cast<std::size_t>(p)];
  }

  // rusage difference end − start.
  void set_rusage(const RusageSnapshot& start, const RusageSnapshot& end) noexcept {
    minor_faults = end.minor_faults - start.minor_faults;
    major_faults = end.major_faults - start.major_faults;
    voluntary_switches = end.voluntary_switches - start.voluntary_switches;
    involuntary_switches = end.involuntary_switches - start.involuntary_switches;
  }

 private:
  static constexpr bool cycle_is_worse(std::int64_t value, std::int64_t worst,
                                       std::int64_t worst_cycle) noexcept {
    return worst_cycle < 0 || value > worst;
  }
};

}  // namespace orbit::fw
