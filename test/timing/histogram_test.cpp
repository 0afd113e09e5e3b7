// LatencyHistogram against independent references: sorted arrays for percentiles, exact integer
// sums for the mean, and the bucket layout's stated 1/64 relative error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <type_traits>
#include <vector>

#include "orbit/fw/latency_histogram.hpp"

namespace {

using orbit::fw::LatencyHistogram;

static_assert(std::is_trivially_copyable_v<LatencyHistogram>);
static_assert(sizeof(LatencyHistogram) < std::size_t{20} * 1024,
              "small enough for ~10 per LoopStats");
static_assert(LatencyHistogram::kMaxLog2 >= 40, "covers at least 2^40 ns");

// Percentiles asked for, in units of 0.01 %: 0.1 % is 10, 99.99 % is 9999.
const std::vector<std::int64_t> kPercentilesCenti = {0,    1,    10,   100,  1000, 2500, 5000,
                                                     7500, 9000, 9900, 9990, 9999, 10000};

// The definition's order statistic, computed in integers: rank r = ceil(p/100 · n), at least 1.
std::int64_t reference_percentile(const std::vector<std::int64_t>& sorted, std::int64_t centi) {
  const auto n = static_cast<std::int64_t>(sorted.size());
  std::int64_t r = (centi * n + 9999) / 10000;
  r = std::clamp<std::int64_t>(r, 1, n);
  return sorted[static_cast<std::size_t>(r - 1)];
}

// percentile() is the upper edge of the true value's bucket: never below it, less than 1/64 above.
void expect_within_bound(const LatencyHistogram& h, std::vector<std::int64_t> values,
                         const char* what) {
  for (auto& v : values) {
    v = std::max<std::int64_t>(v, 0);
  }
  std::sort(values.begin(), values.end());
  for (const std::int64_t centi : kPercentilesCenti) {
    const std::int64_t truth = reference_percentile(values, centi);
    const std::int64_t got = h.percentile(static_cast<double>(centi) / 100.0);
    SCOPED_TRACE(::testing::Message() << what << " p=" << centi / 100.0 << " truth=" << truth
                                      << " got=" << got << " n=" << values.size());
    EXPECT_GE(got, truth);
    EXPECT_LE(static_cast<double>(got - truth), static_cast<double>(truth) / 64.0);
    if (truth < 64) {
      EXPECT_EQ(got, truth);
    }
  }
  EXPECT_EQ(h.percentile(0.0), values.front());
  EXPECT_EQ(h.percentile(100.0), values.back());
}

// Deterministic samples from inverse CDFs of mt19937_64 output (std:: distributions are not
// specified bit-for-bit across standard libraries).
class Samples {
 public:
  explicit Samples(std::uint64_t seed) : rng_(seed) {}
  double uniform01() {  // (0, 1)
    return (static_cast<double>(rng_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  std::int64_t uniform(std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(uniform01() * static_cast<double>(hi - lo));
  }
  std::int64_t exponential(double mean) {
    return static_cast<std::int64_t>(-mean * std::log(uniform01()));
  }
  std::int64_t pareto(double xm, double alpha) {  // heavy tail: alpha 1.1 has a huge variance
    return static_cast<std::int64_t>(std::min(xm / std::pow(uniform01(), 1.0 / alpha), 1e15));
  }
  std::int64_t lognormal(double median, double sigma) {
    const double z =
        std::sqrt(-2.0 * std::log(uniform01())) * std::cos(6.283185307179586 * uniform01());
    return static_cast<std::int64_t>(median * std::exp(sigma * z));
  }

 private:
  std::mt19937_64 rng_;
};

TEST(LatencyHistogram, EmptyReportsZero) {
  const LatencyHistogram h;
  EXPECT_EQ(h.count(), 0);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.max(), 0);
  EXPECT_EQ(h.mean_ns(), 0.0);
  EXPECT_EQ(h.saturated(), 0);
  for (const double p : {0.0, 50.0, 99.9, 100.0}) {
    EXPECT_EQ(h.percentile(p), 0) << p;
  }
  for (int k = 0; k < LatencyHistogram::kLog2Buckets; ++k) {
    EXPECT_EQ(h.count_in_log2_bucket(k), 0);
  }
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  LatencyHistogram h;
  std::vector<std::int64_t> values;
  for (std::int64_t v = 0; v < 64; ++v) {
    for (std::int64_t k = 0; k <= v % 5; ++k) {  // uneven counts
      h.record(v);
      values.push_back(v);
    }
  }
  std::sort(values.begin(), values.end());
  for (std::int64_t centi = 0; centi <= 10000; centi += 37) {
    EXPECT_EQ(h.percentile(static_cast<double>(centi) / 100.0), reference_percentile(values, centi))
        << centi;
  }
  for (int b = 0; b < 64; ++b) {
    EXPECT_EQ(h.count_in_bucket(b), b % 5 + 1);
  }
}

TEST(LatencyHistogram, MedianOfKnownSets) {
  LatencyHistogram h;
  for (const std::int64_t v : {10, 20, 30, 40}) {
    h.record(v);
  }
  EXPECT_EQ(h.percentile(50.0), 20);  // rank ceil(2.0) = 2
  EXPECT_EQ(h.percentile(50.1), 30);  // rank ceil(2.004) = 3
  EXPECT_EQ(h.percentile(25.0), 10);
  EXPECT_EQ(h.percentile(75.0), 30);
  EXPECT_EQ(h.percentile(75.5), 40);

  LatencyHistogram k;  // p99.9 of 1000 samples is the 999th, not the 1000th
  for (std::int64_t v = 1; v <= 1000; ++v) {
    k.record(v == 1000 ? 5000 : 60);
  }
  EXPECT_EQ(k.percentile(99.9), 60);
  EXPECT_EQ(k.percentile(99.95), 5000);
}

TEST(LatencyHistogram, BucketLayoutHasBoundedRelativeWidth) {
  // Edges strictly increase, each bucket's upper edge maps back to it and the next value to the
  // next bucket, and every bucket from 64 ns on is at most 1/64 of its lower edge wide.
  std::int64_t previous_upper = -1;
  for (int b = 0; b < LatencyHistogram::kSaturationBucket; ++b) {
    const std::int64_t upper = LatencyHistogram::bucket_upper(b);
    const std::int64_t lower = previous_upper + 1;
    ASSERT_GT(upper, previous_upper) << b;
    ASSERT_EQ(LatencyHistogram::bucket_of(lower), b) << b;
    ASSERT_EQ(LatencyHistogram::bucket_of(upper), b) << b;
    if (lower >= 64) {
      ASSERT_LE(static_cast<double>(upper - lower + 1), static_cast<double>(lower) / 64.0) << b;
    } else {
      ASSERT_EQ(upper, lower);
    }
    previous_upper = upper;
  }
  EXPECT_EQ(previous_upper + 1, std::int64_t{1} << LatencyHistogram::kMaxLog2);
  EXPECT_EQ(LatencyHistogram::bucket_of(previous_upper + 1), LatencyHistogram::kSaturationBucket);
}

TEST(LatencyHistogram, PercentilesMatchSortedReferenceOnRandomData) {
  Samples gen(20261213);
  struct Case {
    const char* name;
    std::size_t n;
    int kind;
  };
  const Case cases[] = {{"uniform 0..10 ms", 100000, 0},
                        {"exponential 40 us", 100000, 1},
                        {"lognormal heavy", 100000, 2},
                        {"pareto alpha 1.1", 100000, 3},
                        {"bimodal + spikes", 100000, 4},
                        {"tiny uniform", 7, 0},
                        {"single", 1, 1},
                        {"pareto small", 1000, 3}};
  for (const Case& c : cases) {
    LatencyHistogram h;
    std::vector<std::int64_t> values;
    values.reserve(c.n);
    for (std::size_t i = 0; i < c.n; ++i) {
      std::int64_t v = 0;
      switch (c.kind) {
        case 0:
          v = gen.uniform(0, 10'000'000);
          break;
        case 1:
          v = gen.exponential(40'000.0);
          break;
        case 2:
          v = gen.lognormal(40'000.0, 1.5);
          break;
        case 3:
          v = gen.pareto(8'000.0, 1.1);
          break;
        default:  // wake-ups near 40 µs, some near 300 µs, rare multi-ms hypervisor stalls
          v = i % 997 == 0  ? gen.uniform(1'000'000, 30'000'000)
              : i % 10 == 0 ? gen.uniform(250'000, 350'000)
                            : gen.uniform(30'000, 50'000);
      }
      h.record(v);
      values.push_back(v);
    }
    ASSERT_EQ(h.count(), static_cast<std::int64_t>(c.n));
    expect_within_bound(h, values, c.name);
  }
}

TEST(LatencyHistogram, MinMaxMeanAreExact) {
  Samples gen(7);
  LatencyHistogram h;
  std::int64_t sum = 0;
  std::int64_t lo = std::numeric_limits<std::int64_t>::max();
  std::int64_t hi = 0;
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    const std::int64_t v = gen.lognormal(40'000.0, 2.0);
    h.record(v);
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_EQ(h.min(), lo);
  EXPECT_EQ(h.max(), hi);
  // sum < 2^53 here, so the reference sum is exact in a double.
  ASSERT_LT(sum, std::int64_t{1} << 53);
  EXPECT_DOUBLE_EQ(h.mean_ns(), static_cast<double>(sum) / n);  // exact up to rounding
}

TEST(LatencyHistogram, MeanDoesNotOverflowWithHugeValues) {
  LatencyHistogram h;
  const std::int64_t big = std::numeric_limits<std::int64_t>::max();
  for (int i = 0; i < 4; ++i) {
    h.record(big);  // the sum is 2^65 - 4: beyond 64 bits
  }
  EXPECT_EQ(h.mean_ns(), static_cast<double>(big));
  h.record(0);
  EXPECT_DOUBLE_EQ(h.mean_ns(), static_cast<double>(big) * 0.8);
}

TEST(LatencyHistogram, MergeEqualsRecordingBoth) {
  Samples gen(99);
  LatencyHistogram a;
  LatencyHistogram b;
  LatencyHistogram both;
  for (int i = 0; i < 20000; ++i) {
    const std::int64_t v = i % 3 == 0 ? gen.pareto(1000.0, 1.2) : gen.uniform(-100, 5000);
    (i % 2 == 0 ? a : b).record(v);
    both.record(v);
  }
  both.record(std::int64_t{1} << 50);
  b.record(std::int64_t{1} << 50);

  LatencyHistogram merged = a;
  merged.merge(b);
  EXPECT_EQ(merged.count(), both.count());
  EXPECT_EQ(merged.min(), both.min());
  EXPECT_EQ(merged.max(), both.max());
  EXPECT_EQ(merged.mean_ns(), both.mean_ns());
  EXPECT_EQ(merged.saturated(), both.saturated());
  for (int i = 0; i < LatencyHistogram::kBucketCount; ++i) {
    ASSERT_EQ(merged.count_in_bucket(i), both.count_in_bucket(i)) << i;
  }

  LatencyHistogram from_empty;  // min/max must come from the other side, not from the zeros
  from_empty.merge(b);
  EXPECT_EQ(from_empty.min(), b.min());
  EXPECT_EQ(from_empty.max(), b.max());
  LatencyHistogram unchanged = b;
  unchanged.merge(LatencyHistogram{});
  EXPECT_EQ(unchanged.count(), b.count());
  EXPECT_EQ(unchanged.min(), b.min());
}

TEST(LatencyHistogram, SaturatesAboveRange) {
  LatencyHistogram h;
  const std::int64_t edge = std::int64_t{1} << LatencyHistogram::kMaxLog2;
  h.record(edge - 1);  // the largest tracked value
  h.record(edge);
  h.record(edge * 64);
  h.record(std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(h.saturated(), 3);
  EXPECT_EQ(h.count(), 4);
  EXPECT_EQ(h.max(), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(h.count_in_log2_bucket(LatencyHistogram::kMaxLog2 - 1), 1);
  EXPECT_EQ(h.percentile(10.0), edge - 1);  // the last regular bucket's upper edge
  EXPECT_EQ(h.percentile(50.0), std::numeric_limits<std::int64_t>::max());  // saturated → max
  std::int64_t in_log2 = 0;
  for (int k = 0; k < LatencyHistogram::kLog2Buckets; ++k) {
    in_log2 += h.count_in_log2_bucket(k);
  }
  EXPECT_EQ(in_log2 + h.saturated(), h.count());
}

TEST(LatencyHistogram, NegativeValuesCountAsZero) {
  LatencyHistogram h;
  h.record(-5);
  EXPECT_EQ(h.count(), 1);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.max(), 0);
  EXPECT_EQ(h.count_in_bucket(0), 1);
  h.record(std::numeric_limits<std::int64_t>::min());
  h.record(10);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.max(), 10);
  EXPECT_EQ(h.count_in_bucket(0), 2);
  EXPECT_DOUBLE_EQ(h.mean_ns(), 10.0 / 3.0);
  EXPECT_EQ(h.percentile(50.0), 0);
}

TEST(LatencyHistogram, PercentileArgumentEdges) {
  LatencyHistogram h;
  for (const std::int64_t v : {700, 100'000, 3'000'001}) {
    h.record(v);
  }
  EXPECT_EQ(h.percentile(0.0), 700);
  EXPECT_EQ(h.percentile(100.0), 3'000'001);  // exact max, not its bucket edge
  EXPECT_EQ(h.percentile(-3.0), 700);
  EXPECT_EQ(h.percentile(250.0), 3'000'001);
  EXPECT_EQ(h.percentile(std::numeric_limits<double>::quiet_NaN()), 700);
  EXPECT_EQ(h.percentile(1e-9), 700);  // rank 1: clamped to min although the bucket edge is higher
}

TEST(LatencyHistogram, Log2BucketsCountPowersOfTwo) {
  LatencyHistogram h;
  for (const std::int64_t v : {0, 1, 2, 3, 4, 63, 64, 127, 128, 1000, 1023, 1024}) {
    h.record(v);
  }
  EXPECT_EQ(h.count_in_log2_bucket(0), 2);  // 0, 1
  EXPECT_EQ(h.count_in_log2_bucket(1), 2);  // 2, 3
  EXPECT_EQ(h.count_in_log2_bucket(2), 1);  // 4
  EXPECT_EQ(h.count_in_log2_bucket(5), 1);  // 63
  EXPECT_EQ(h.count_in_log2_bucket(6), 2);  // 64, 127
  EXPECT_EQ(h.count_in_log2_bucket(7), 1);  // 128
  EXPECT_EQ(h.count_in_log2_bucket(9), 2);  // 1000, 1023
  EXPECT_EQ(h.count_in_log2_bucket(10), 1);
  EXPECT_EQ(h.count_in_log2_bucket(-1), 0);
  EXPECT_EQ(h.count_in_log2_bucket(LatencyHistogram::kLog2Buckets), 0);
}

TEST(LatencyHistogram, ClearForgetsEverything) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(5);
  h->record(std::int64_t{1} << 45);
  h->clear();
  EXPECT_EQ(h->count(), 0);
  EXPECT_EQ(h->saturated(), 0);
  EXPECT_EQ(h->max(), 0);
  EXPECT_EQ(h->count_in_bucket(5), 0);
  h->record(9);
  EXPECT_EQ(h->min(), 9);
  EXPECT_EQ(h->mean_ns(), 9.0);
}

}  // namespace
