// Google Benchmark targets for the QP family of qp-benchmark.md. Each iteration is one solve call
// (factorizations included) on a solver set up beforehand; problems are cycled in order.
// For the reference method (medians, p99, max) use `orbit-qp bench`.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "qp_test_util.hpp"

namespace qp = orbit::control::qp;

namespace {

const std::vector<qp::testing::BenchQp>& cold_family() {
  static const std::vector<qp::testing::BenchQp> problems = [] {
    std::vector<qp::testing::BenchQp> v(qp::bench::kColdCount);
    qp::bench::ColdFamily family;
    qp::bench::BenchProblem b;
    for (auto& p : v) {
      family.next(b);
      qp::testing::to_problem(b, p);
    }
    return v;
  }();
  return problems;
}

const std::vector<qp::testing::BenchQp>& warm_sequence() {
  static const std::vector<qp::testing::BenchQp> problems = [] {
    std::vector<qp::testing::BenchQp> v(qp::bench::kWarmSteps);
    const qp::bench::WarmSequence seq;
    qp::bench::BenchProblem b;
    for (int t = 0; t < qp::bench::kWarmSteps; ++t) {
      seq.step(t, b);
      qp::testing::to_problem(b, v[static_cast<std::size_t>(t)]);
    }
    return v;
  }();
  return problems;
}

void run(benchmark::State& state, const std::vector<qp::testing::BenchQp>& problems,
         bool warm_start) {
  auto solver = std::make_unique<qp::testing::BenchSolver>();
  qp::Settings settings;
  settings.warm_start = warm_start;
  std::size_t k = 0;
  long iterations = 0, not_optimal = 0;
  for (auto _ : state) {
    const auto& r = solver->solve(problems[k], settings);
    benchmark::DoNotOptimize(r.x.data());
    iterations += r.iterations;
    not_optimal += static_cast<long>(r.status != qp::Status::optimal);
    if (++k == problems.size()) {
      k = 0;
    }
  }
  state.counters["qp_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  state.counters["not_optimal"] = static_cast<double>(not_optimal);
}

void BM_QpColdFamily(benchmark::State& state) {
  run(state, cold_family(), false);
}
void BM_QpWarmSequence(benchmark::State& state) {
  run(state, warm_sequence(), true);
}
// The warm sequence solved cold, to show what the warm start saves.
void BM_QpWarmSequenceCold(benchmark::State& state) {
  run(state, warm_sequence(), false);
}

BENCHMARK(BM_QpColdFamily);
BENCHMARK(BM_QpWarmSequence);
BENCHMARK(BM_QpWarmSequenceCold);

}  // namespace

BENCHMARK_MAIN();
