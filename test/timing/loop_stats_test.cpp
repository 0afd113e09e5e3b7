// LoopStats::record_cycle on the synthetic schedule (synthetic_schedule.hpp) against its
// hand-worked table, plus the small helpers.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>

#include "orbit/fw/loop_stats.hpp"
#include "synthetic_schedule.hpp"

namespace {

using orbit::fw::LoopStats;
using orbit::fw::Phase;

TEST(LoopStats, SyntheticScheduleGivesTheHandWorkedAnswers) {
  auto s = std::make_unique<LoopStats>();
  orbit::test::run_synthetic_schedule(*s);

  EXPECT_EQ(s->period_ns, 1'000'000);
  EXPECT_EQ(s->cycles, 7);
  EXPECT_EQ(s->overruns, 3);
  EXPECT_EQ(s->longest_overrun_streak, 2);
  EXPECT_EQ(s->current_overrun_streak, 1);  // the last cycle overran
  EXPECT_EQ(s->skipped_releases, 1);

  EXPECT_EQ(s->wake_latency.count(), 7);
  EXPECT_EQ(s->wake_latency.min(), 1'000);
  EXPECT_EQ(s->wake_latency.max(), 300'000);
  EXPECT_DOUBLE_EQ(s->wake_latency.mean_ns(),
                   (10'000.0 + 5'000 + 300'000 + 107'500 + 20'000 + 1'000 + 2'000) / 7);
  EXPECT_EQ(s->worst_wake_latency_ns, 300'000);
  EXPECT_EQ(s->worst_wake_cycle, 2);

  EXPECT_EQ(s->period_jitter.count(), 6);  // from the 2nd cycle
  EXPECT_EQ(s->period_jitter.min(), 1'000);
  EXPECT_EQ(s->period_jitter.max(), 912'500);
  EXPECT_DOUBLE_EQ(s->period_jitter.mean_ns(),
                   (5'000.0 + 295'000 + 192'500 + 912'500 + 19'000 + 1'000) / 6);
  EXPECT_EQ(s->interval_min_ns, 807'500);
  EXPECT_EQ(s->interval_max_ns, 1'912'500);

  EXPECT_EQ(s->response.count(), 7);
  EXPECT_EQ(s->response.min(), 11'000);
  EXPECT_EQ(s->response.max(), 1'509'000);
  EXPECT_EQ(s->worst_response_ns, 1'509'000);
  EXPECT_EQ(s->worst_response_cycle, 6);

  const auto& control = s->phase_hist(Phase::control);
  EXPECT_EQ(control.count(), 7);
  EXPECT_EQ(control.min(), 3'000);
  EXPECT_EQ(control.max(), 1'500'000);
  // rank 4 is 3000 ns, in the 32 ns wide bucket [2976, 3007] of [2048, 4096): its upper edge.
  EXPECT_EQ(control.percentile(50.0), 3'007);
  const auto& sample = s->phase_hist(Phase::sample);
  EXPECT_EQ(sample.min(), 1'000);
  EXPECT_EQ(sample.max(), 1'000);
  EXPECT_EQ(s->phase_hist(Phase::record).max(), 2'000);
  EXPECT_EQ(s->cycle_exec.count(), 7);
  EXPECT_EQ(s->cycle_exec.min(), 10'000);
  EXPECT_EQ(s->cycle_exec.max(), 1'507'000);
}

TEST(LoopStats, WorstKeepsTheFirstCycleOfATie) {
  auto s = std::make_unique<LoopStats>();
  s->reset(4'000'000);
  const std::array<std::int64_t, orbit::fw::kPhaseCount> phases{};
  s->record_cycle(10, 0, 50'000, 60'000, phases, false);
  s->record_cycle(11, 4'000'000, 4'050'000, 4'060'000, phases, false);
  EXPECT_EQ(s->worst_wake_cycle, 10);
  EXPECT_EQ(s->worst_response_cycle, 10);
  s->record_cycle(12, 8'000'000, 8'050'001, 8'060'001, phases, false);
  EXPECT_EQ(s->worst_wake_cycle, 12);
  EXPECT_EQ(s->worst_wake_latency_ns, 50'001);
}

TEST(LoopStats, FirstCycleHasNoIntervalAndNegativeLatencyIsZero) {
  auto s = std::make_unique<LoopStats>();
  s->reset(4'000'000);
  const std::array<std::int64_t, orbit::fw::kPhaseCount> phases{100, 100, 100, 100, 100, -50};
  s->record_cycle(0, 1'000, 900, 1'500, phases, false);  // wake 100 ns "early"
  EXPECT_EQ(s->period_jitter.count(), 0);
  EXPECT_EQ(s->interval_min_ns, 0);
  EXPECT_EQ(s->interval_max_ns, 0);
  EXPECT_EQ(s->wake_latency.max(), 0);
  EXPECT_EQ(s->worst_wake_latency_ns, 0);
  EXPECT_EQ(s->worst_wake_cycle, 0);
  EXPECT_EQ(s->cycle_exec.max(), 500);  // negative phase time counts as 0, like its histogram
  EXPECT_EQ(s->phase_hist(Phase::record).max(), 0);
}

TEST(LoopStats, OverrunCriterionIsTheNextRelease) {
  EXPECT_FALSE(LoopStats::overrun_at(0, 4'000'000, 4'000'000));  // ends exactly at the release
  EXPECT_TRUE(LoopStats::overrun_at(0, 4'000'001, 4'000'000));
  EXPECT_FALSE(LoopStats::overrun_at(8'000'000, 8'100'000, 4'000'000));
}

TEST(LoopStats, ResetClearsEverything) {
  auto s = std::make_unique<LoopStats>();
  orbit::test::run_synthetic_schedule(*s);
  s->rt_allocations = 0;
  s->minor_faults = 3;
  s->reset(2'000'000);
  EXPECT_EQ(s->period_ns, 2'000'000);
  EXPECT_EQ(s->cycles, 0);
  EXPECT_EQ(s->overruns, 0);
  EXPECT_EQ(s->longest_overrun_streak, 0);
  EXPECT_EQ(s->current_overrun_streak, 0);
  EXPECT_EQ(s->skipped_releases, 0);
  EXPECT_EQ(s->wake_latency.count(), 0);
  EXPECT_EQ(s->period_jitter.count(), 0);
  EXPECT_EQ(s->response.count(), 0);
  EXPECT_EQ(s->cycle_exec.count(), 0);
  for (const auto& h : s->phase) {
    EXPECT_EQ(h.count(), 0);
  }
  EXPECT_EQ(s->worst_wake_cycle, -1);
  EXPECT_EQ(s->worst_response_cycle, -1);
  EXPECT_EQ(s->minor_faults, 0);
  EXPECT_EQ(s->rt_allocations, -1);
}

TEST(LoopStats, RusageDeltaOfThisThread) {
  orbit::fw::RusageSnapshot before;
  orbit::fw::RusageSnapshot after;
  ASSERT_TRUE(orbit::fw::read_thread_rusage(before));
  // Touch fresh pages so the minor-fault counter must move.
  auto pages = std::make_unique<char[]>(std::size_t{64} * 4096);
  for (int i = 0; i < 64; ++i) {
    pages[static_cast<std::size_t>(i) * 4096] = static_cast<char>(i);
  }
  ASSERT_TRUE(orbit::fw::read_thread_rusage(after));
  auto stats = std::make_unique<LoopStats>();
  LoopStats& s = *stats;
  s.set_rusage(before, after);
  EXPECT_GE(s.minor_faults, 0);
  EXPECT_GE(s.major_faults, 0);
  EXPECT_GE(s.voluntary_switches, 0);
  EXPECT_GE(s.involuntary_switches, 0);
  EXPECT_EQ(s.minor_faults, after.minor_faults - before.minor_faults);

  const orbit::fw::RusageSnapshot a{10, 1, 5, 7};
  const orbit::fw::RusageSnapshot b{12, 1, 9, 8};
  s.set_rusage(a, b);
  EXPECT_EQ(s.minor_faults, 2);
  EXPECT_EQ(s.major_faults, 0);
  EXPECT_EQ(s.voluntary_switches, 4);
  EXPECT_EQ(s.involuntary_switches, 1);
}

}  // namespace
