// A hand-made 7-cycle schedule at a 1 ms period with known answers, fed to LoopStats the way the RT
// loop does: two overruns in a row, a re-anchoring that skips one release, a lone overrun at the
// end. The expected values below are worked out by hand from the table, not by the code under test.
#pragma once

#include <array>
#include <cstdint>

#include "orbit/fw/loop_stats.hpp"

namespace orbit::test {

struct SyntheticCycle {
  std::int64_t release_ns;
  std::int64_t wake_ns;
  std::int64_t control_ns;  // the other phases are fixed: 1, 2, -, 1, 1, 2 µs (7 µs)
};

inline constexpr std::int64_t kSyntheticPeriodNs = 1'000'000;
inline constexpr std::int64_t kOtherPhasesNs = 7'000;

// cycle  release    wake       latency  work     end        response  overrun  interval/jitter
// 0      0          10'000     10'000   10'000   20'000     20'000    no       -
// 1      1'000'000  1'005'000  5'000    10'000   1'015'000  15'000    no       995'000/5'000
// 2      2'000'000  2'300'000  300'000  807'000  3'107'000  1'107'000 yes (1)  1'295'000/295'000
// 3      3'000'000  3'107'500  107'500  907'000  4'014'500  1'014'500 yes (2)  807'500/192'500
//        (release 4 ms skipped: the loop re-anchors to 5 ms)
// 4      5'000'000  5'020'000  20'000   10'000   5'030'000  30'000    no       1'912'500/912'500
// 5      6'000'000  6'001'000  1'000    10'000   6'011'000  11'000    no       981'000/19'000
// 6      7'000'000  7'002'000  2'000    1'507'000 8'509'000 1'509'000 yes (1)  1'001'000/1'000
inline constexpr std::array<SyntheticCycle, 7> kSyntheticSchedule{{
    {0, 10'000, 3'000},
    {1'000'000, 1'005'000, 3'000},
    {2'000'000, 2'300'000, 800'000},
    {3'000'000, 3'107'500, 900'000},
    {5'000'000, 5'020'000, 3'000},
    {6'000'000, 6'001'000, 3'000},
    {7'000'000, 7'002'000, 1'500'000},
}};

// Runs the schedule through `s` (after reset) as the loop would, including skipped_releases.
inline void run_synthetic_schedule(fw::LoopStats& s) {
  s.reset(kSyntheticPeriodNs);
  for (std::size_t i = 0; i < kSyntheticSchedule.size(); ++i) {
    const SyntheticCycle& c = kSyntheticSchedule[i];
    const std::array<std::int64_t, fw::kPhaseCount> phases{1'000, 2'000, c.control_ns,
                                                           1'000, 1'000, 2'000};
    const std::int64_t end = c.wake_ns + kOtherPhasesNs + c.control_ns;
    const bool overran = fw::LoopStats::overrun_at(c.release_ns, end, kSyntheticPeriodNs);
    s.record_cycle(static_cast<std::int64_t>(i), c.release_ns, c.wake_ns, end, phases, overran);
    if (i == 3) {
      s.skipped_releases += 1;  // the loop's own bookkeeping when it re-anchors
    }
  }
}

}  // namespace orbit::test
