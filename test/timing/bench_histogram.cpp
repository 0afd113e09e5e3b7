// Cost of the RT-path recording: LatencyHistogram::record() and LoopStats::record_cycle(), on
// values spread like wake-up latencies (so the bucket index varies and branches are not trivial).
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <memory>

#include "orbit/fw/latency_histogram.hpp"
#include "orbit/fw/loop_stats.hpp"

namespace {

// 1024 pseudo-random values from ~10 ns to ~4 ms (xorshift, fixed seed).
std::array<std::int64_t, 1024> spread_values() {
  std::array<std::int64_t, 1024> v{};
  std::uint64_t x = 0x9E3779B97F4A7C15ULL;
  for (auto& e : v) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    e = static_cast<std::int64_t>((x & 0xFFFF) << (x >> 60));
  }
  return v;
}

void BM_HistogramRecord(benchmark::State& state) {
  auto h = std::make_unique<orbit::fw::LatencyHistogram>();
  const auto values = spread_values();
  std::size_t i = 0;
  for (auto _ : state) {
    h->record(values[i++ & 1023]);
  }
  benchmark::DoNotOptimize(h->count());
}
BENCHMARK(BM_HistogramRecord);

void BM_LoopStatsRecordCycle(benchmark::State& state) {
  auto s = std::make_unique<orbit::fw::LoopStats>();
  s->reset(4'000'000);
  const auto values = spread_values();
  std::int64_t c = 0;
  std::array<std::int64_t, orbit::fw::kPhaseCount> phases{};
  for (auto _ : state) {
    const std::int64_t release = c * 4'000'000;
    const std::int64_t wake = release + values[static_cast<std::size_t>(c) & 1023];
    for (std::size_t k = 0; k < phases.size(); ++k) {
      phases[k] = values[(static_cast<std::size_t>(c) + k * 97) & 1023] >> 4;
    }
    const std::int64_t end = wake + 50'000;
    s->record_cycle(c, release, wake, end, phases,
                    orbit::fw::LoopStats::overrun_at(release, end, s->period_ns));
    ++c;
  }
  benchmark::DoNotOptimize(s->cycles);
}
BENCHMARK(BM_LoopStatsRecordCycle);

// The after-run side, for scale: one percentile scans the buckets.
void BM_HistogramPercentile(benchmark::State& state) {
  auto h = std::make_unique<orbit::fw::LatencyHistogram>();
  for (const std::int64_t v : spread_values()) {
    h->record(v);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(h->percentile(99.9));
  }
}
BENCHMARK(BM_HistogramPercentile);

}  // namespace

BENCHMARK_MAIN();
