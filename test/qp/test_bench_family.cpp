// The generator must reproduce the benchmark family of qp-benchmark.md bit for bit.
#include <gtest/gtest.h>

#include "orbit/control/qp/bench_family.hpp"

namespace bench = orbit::control::qp::bench;

TEST(BenchFamily, ColdFamilyHashMatchesReference) {
  bench::ColdFamily family;
  bench::ProblemHash hash;
  bench::BenchProblem p;
  int neq_min = 99, neq_max = 0, nin_min = 99, nin_max = 0;
  for (int k = 0; k < bench::kColdCount; ++k) {
    family.next(p);
    hash.add(p);
    neq_min = std::min(neq_min, p.neq);
    neq_max = std::max(neq_max, p.neq);
    nin_min = std::min(nin_min, p.nin);
    nin_max = std::max(nin_max, p.nin);
  }
  EXPECT_EQ(hash.value(), bench::kColdHash) << std::hex << hash.value();
  EXPECT_EQ(neq_min, 4);
  EXPECT_EQ(neq_max, 6);
  EXPECT_EQ(nin_min, 2);
  EXPECT_EQ(nin_max, 10);
}

TEST(BenchFamily, WarmSequenceHashMatchesReference) {
  const bench::WarmSequence seq;
  bench::ProblemHash hash;
  bench::BenchProblem p;
  for (int t = 0; t < bench::kWarmSteps; ++t) {
    seq.step(t, p);
    EXPECT_EQ(p.neq, 5);
    EXPECT_EQ(p.nin, 6);
    hash.add(p);
  }
  EXPECT_EQ(hash.value(), bench::kWarmHash) << std::hex << hash.value();
}

TEST(BenchFamily, SplitMixFirstValuesAreTheReferenceOnes) {
  // splitmix64 with seed 0 starts 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4 (Vigna's reference code).
  bench::SplitMix64 rng(0);
  EXPECT_EQ(rng.next(), 0xe220a8397b1dcdafull);
  EXPECT_EQ(rng.next(), 0x6e789e6aa1b965f4ull);
}
