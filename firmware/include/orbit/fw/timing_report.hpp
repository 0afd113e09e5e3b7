// The timing report of `orbitd --hal sim --timing-run SECONDS --report FILE.json` (issue 5): a
// description of the system the loop ran on, and the loop's LoopStats as JSON and as a short
// terminal summary, in the spirit of cyclictest. Init/after-run code: allocates, may throw.
//
// JSON layout (format "orbit-timing-report/1"). Durations are in microseconds, written exactly from
// integer nanoseconds with 3 decimals (e.g. 41.216); a statistic that is undefined (no samples,
// e.g. period jitter of a 1-cycle run) is null, never NaN. Counts are integers.
//
// {
//   "format": "orbit-timing-report/1",
//   "setup": {
//     "kernel_release": "6.1.0-18-amd64",          uname -r
//     "kernel_version": "#1 SMP PREEMPT_DYNAMIC …", uname -v
//     "preemption_model": "PREEMPT_DYNAMIC (voluntary)",  see describe_system()
//     "clocksource": "kvm-clock",
//     "online_cpus": 2, "isolated_cpus": "",        /sys/devices/system/cpu/isolated
//     "rt_throttling": "950000/1000000",            sched_rt_runtime_us/sched_rt_period_us
//     "load_average": "0.52 0.61 0.70",             /proc/loadavg when the run started
//     "hal": "sim", "policy": "SCHED_FIFO", "priority": 80,
//     "cpu": 1,                                     the CPU the RT thread is pinned to; null:
//     unpinned "memory_locked": true, "period_us": 4000.000, "duration_s": 60.000, "started_utc":
//     "2026-12-13T15:20:00Z", "command_line": "orbitd --hal sim …"
//   },
//   "cycles": 15000,
//   "wake_latency_us": {                            actual wake-up − planned release
//     "samples": 15000, "min", "p50", "p90", "p99", "p99_9", "max", "mean",
//     "histogram_log2": [ {"lo_us": 32.768, "hi_us": 65.536, "count": 14000}, … ]
//   },                                              only non-empty buckets, [lo, hi); a last entry
//                                                   with "hi_us": null holds saturated samples
//   "period_jitter_us": { "samples", "min", "p50", "p90", "p99", "p99_9", "max", "mean",
//                         "interval_min_us", "interval_max_us" },  |wake-to-wake − period|
//   "execution_us": {                               execution time per phase and for the cycle
//     "sample": {"samples", "min", "p50", "p90", "p99", "p99_9", "max", "mean"},
//     "estimate": {…}, "control": {…}, "supervise": {…}, "actuate": {…}, "record": {…},
//     "cycle": {…}                                  all six phases together
//   },
//   "response_us": { "samples", "min", "p50", "p90", "p99", "p99_9", "max", "mean",
//                    "deadline_us": 4000.000, "worst_cycle": 8123 },  release → end of work
//   "overruns": { "count", "longest_streak", "skipped_releases",
//                 "criterion": "work ended after the next release",
//                 "handling": "re-anchored to the next release, no catch-up" },
//   "rt_thread": { "minor_faults", "major_faults", "voluntary_switches", "involuntary_switches",
//                  "allocations" },             getrusage(RUSAGE_THREAD) deltas; allocations null
//                                                   when not counted
//   "worst": { "wake_latency_us", "cycle", "response_us", "response_cycle" }  cycle null if none
// }
//
// Percentiles follow LatencyHistogram::percentile(): the upper edge of the sample's bucket, at
// most 1/64 (1.6 %) above the true order statistic; min, max and mean are exact.
#pragma once

#include <ostream>
#include <string>

#include "orbit/fw/loop_stats.hpp"

namespace orbit::fw {

struct TimingSetup {
  // Filled by describe_system().
  std::string kernel_release;    // uname().release
  std::string kernel_version;    // uname().version
  std::string preemption_model;  // PREEMPT_RT / PREEMPT_DYNAMIC [(mode)] / PREEMPT / none
  std::string clocksource;       // current_clocksource, "unknown" if unreadable
  int online_cpus = 0;
  std::string isolated_cpus;  // "" if none
  std::string rt_throttling;  // "950000/1000000"; "-1/1000000" means unthrottled; "unknown"
  std::string load_average;   // the three /proc/loadavg averages, "unknown" if unreadable
  std::string started_utc;    // ISO 8601, the time describe_system() ran; overwrite at loop start
  // Filled by the caller (orbitd).
  std::string hal;             // "sim" or "can"
  std::string policy;          // "SCHED_FIFO" or "SCHED_OTHER (--no-rt)"
  int priority = 0;            // of the RT thread, as actually set
  int cpu = -1;                // CPU the RT thread is pinned to; -1: not pinned
  bool memory_locked = false;  // mlockall succeeded
  double period_s = 0.0;
  double duration_s = 0.0;
  std::string command_line;  // join_command_line(argc, argv)
};

// Reads uname(), /sys and /proc. The preemption model comes from the tokens of uname().version
// (PREEMPT_RT, or "PREEMPT RT" on older RT kernels; PREEMPT_DYNAMIC; PREEMPT; else "none") and
// /sys/kernel/realtime (= 1 on RT kernels). For PREEMPT_DYNAMIC the active mode is appended, e.g.
// "PREEMPT_DYNAMIC (voluntary)", when /sys/kernel/debug/sched/preempt is readable (root + debugfs).
// Never throws for an unreadable file: that field says "unknown" (or is empty where documented).
TimingSetup describe_system();

// The preemption model of a uname().version string, given /sys/kernel/realtime's content and
// /sys/kernel/debug/sched/preempt's content ("" when unreadable). Exposed for tests.
std::string preemption_model_of(const std::string& uname_version, const std::string& realtime,
                                const std::string& sched_preempt);

// "now" as 2026-12-13T15:20:00Z.
std::string utc_timestamp_now();

// argv joined with spaces; arguments with spaces or quotes are single-quoted shell-style.
std::string join_command_line(int argc, const char* const* argv);

// The layout above, followed by a newline.
void write_timing_report_json(std::ostream& os, const TimingSetup& setup, const LoopStats& s);

// About eight lines for a terminal, each ending in '\n'.
std::string timing_summary(const TimingSetup& setup, const LoopStats& s);

}  // namespace orbit::fw
