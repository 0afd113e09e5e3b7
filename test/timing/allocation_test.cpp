// No heap on the RT path (DESIGN §3): LatencyHistogram::record() and LoopStats::record_cycle()
// (and the rusage snapshot the loop takes on the RT thread) allocate nothing.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "orbit/fw/latency_histogram.hpp"
#include "orbit/fw/loop_stats.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace {

TEST(TimingAllocation, CounterIsActive) {
  // Otherwise the zero counts below would prove nothing.
  ASSERT_STRNE(orbit::test::allocation_counting_mechanism(), "none");
  long allocations = 0;
  {
    orbit::test::AllocationCounter counter;
    // volatile: the compiler may not elide this new/delete pair.
    int* volatile p = new int(1);
    allocations = counter.allocations();
    delete p;
  }
  EXPECT_GE(allocations, 1);
}

TEST(TimingAllocation, HistogramRecordAllocatesNothing) {
  auto h = std::make_unique<orbit::fw::LatencyHistogram>();  // init time: may allocate
  long allocations = -1;
  long deallocations = -1;
  {
    orbit::test::AllocationCounter counter;
    std::int64_t v = 1;
    for (int i = 0; i < 10000; ++i) {  // every bucket range, negatives and saturation
      h->record(v);
      h->record(-v);
      v = v * 3 + 1;
      if (v < 0 || v > (std::int64_t{1} << 50)) {
        v = 1;
      }
    }
    h->record(INT64_MAX);
    allocations = counter.allocations();
    deallocations = counter.deallocations();
  }
  EXPECT_GT(h->saturated(), 0);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(deallocations, 0);
}

TEST(TimingAllocation, RecordCycleAndRusageAllocateNothing) {
  auto s = std::make_unique<orbit::fw::LoopStats>();
  s->reset(4'000'000);
  long allocations = -1;
  long deallocations = -1;
  {
    orbit::test::AllocationCounter counter;
    orbit::fw::RusageSnapshot start;
    orbit::fw::RusageSnapshot end;
    orbit::fw::read_thread_rusage(start);
    std::array<std::int64_t, orbit::fw::kPhaseCount> phases{};
    for (std::int64_t c = 0; c < 20000; ++c) {
      const std::int64_t release = c * 4'000'000;
      const std::int64_t wake = release + 30'000 + (c * 7919) % 500'000;
      for (int i = 0; i < orbit::fw::kPhaseCount; ++i) {
        phases[static_cast<std::size_t>(i)] = 1'000 + (c * (i + 3)) % 20'000;
      }
      const std::int64_t end = wake + ((c % 101 == 0) ? 5'000'000 : 60'000);
      s->record_cycle(c, release, wake, end, phases,
                      orbit::fw::LoopStats::overrun_at(release, end, s->period_ns));
    }
    orbit::fw::read_thread_rusage(end);
    s->set_rusage(start, end);
    allocations = counter.allocations();
    deallocations = counter.deallocations();
  }
  EXPECT_GT(s->overruns, 0) << "the overrun path was exercised";
  EXPECT_EQ(s->cycles, 20000);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(deallocations, 0);
}

}  // namespace
