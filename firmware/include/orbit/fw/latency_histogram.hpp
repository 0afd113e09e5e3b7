// LatencyHistogram: a fixed-size log-linear histogram of durations in nanoseconds, recorded by the
// RT thread in O(1) without heap or locks, read after the run for percentiles and a log2 histogram.
//
// Buckets (the HDR-histogram idea). A value v (ns, std::int64_t) goes to
//  * bucket v itself when v < 64 (exact: 0..63 ns are counted per nanosecond);
//  * otherwise, with e = floor(log2 v) in [6, kMaxLog2): one of 64 equal sub-buckets of [2^e,
//  2^(e+1)),
//    each 2^(e-6) ns wide. Any value in such a bucket is at least 2^e, so the bucket width is at
//    most 1/64 of the value: a percentile reported as the bucket's upper edge is never below the
//    true value and exceeds it by less than 1/64 (1.6 %) of it.
//  * the saturation bucket when v >= 2^kMaxLog2 ns (2^42 ns, about 73 minutes); counted by
//    saturated(). Percentiles that fall there report max(), which is exact.
// Negative values (a wake-up "before" the planned release cannot happen with TIMER_ABSTIME, but a
// clock mix-up might produce one) are recorded as 0, in every statistic including min and mean.
//
// Size: 64 exact + 36 × 64 log-linear + 1 saturation bucket = 2369 counters of 8 bytes ≈ 19 KB.
// The object holds its storage (no heap) and is trivially copyable: create it at init time (as a
// member of a long-lived object), never on the RT thread's stack.
//
// Mean. The sum is kept exactly in an unsigned 128-bit integer: every recorded value is in
// [0, 2^63), so the sum cannot overflow before 2^65 samples (at 1 MHz: over a million years).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace orbit::fw {

class LatencyHistogram {
 public:
  // Values >= 2^kMaxLog2 ns are saturated.
  static constexpr int kMaxLog2 = 42;
  // Log2 buckets for reports: k in [0, kLog2Buckets) holds [2^k, 2^(k+1)) ns, k = 0 holds [0, 2).
  // Together with saturated() they hold every sample.
  static constexpr int kLog2Buckets = kMaxLog2;
  static constexpr int kSubBucketBits = 6;
  static constexpr int kSubBuckets = 1 << kSubBucketBits;  // 64
  // Index of the saturation bucket; the total number of buckets is one more.
  static constexpr int kSaturationBucket = kSubBuckets * (kMaxLog2 - kSubBucketBits + 1);
  static constexpr int kBucketCount = kSaturationBucket + 1;

  void record(std::int64_t ns) noexcept {
    const std::int64_t v = ns < 0 ? 0 : ns;
    ++counts_[static_cast<std::size_t>(bucket_of(v))];
    if (count_ == 0) {
      min_ = v;
      max_ = v;
    } else {
      min_ = std::min(min_, v);
      max_ = std::max(max_, v);
    }
    ++count_;
    sum_ += static_cast<Sum>(v);
  }

  std::int64_t count() const noexcept { return count_; }
  // Exact extremes of the recorded (negative → 0) values; 0 when empty.
  std::int64_t min() const noexcept { return min_; }
  std::int64_t max() const noexcept { return max_; }
  // Samples >= 2^kMaxLog2 ns.
  std::int64_t saturated() const noexcept { return counts_[kSaturationBucket]; }
  // The exact sum divided by count in long double, then rounded to double; 0 when empty.
  double mean_ns() const noexcept {
    if (count_ == 0) {
      return 0.0;
    }
    return static_cast<double>(static_cast<long double>(sum_) / static_cast<long double>(count_));
  }

  // The p-th percentile, p in [0, 100] (values outside are clamped; NaN counts as 0).
  // Definition: let n = count() and r = ceil(p / 100 · n), at least 1 (the rank, computed exactly
  // in integers after rounding p to a multiple of 1e-6, so that a decimal p such as 99.9 gives the
  // expected rank: p99.9 of 1000 samples is the 999th, not the 1000th). The true percentile is the
  // r-th smallest sample x_r, the smallest recorded value with at least p % of the samples <= it.
  // Reported is the upper edge (the largest value) of x_r's bucket, clamped to [min(), max()]; so
  // x_r <= percentile(p) < x_r · (1 + 1/64), and exactly x_r when x_r < 64 ns, when r = 1 (min())
  // or r = n (max()), or when the bucket's upper edge exceeds max(). p = 0 → min(), p = 100 →
  // max(); empty → 0. O(kBucketCount): for after-run reports.
  std::int64_t percentile(double p) const noexcept {
    if (count_ == 0) {
      return 0;
    }
    if (!(p > 0.0)) {  // also NaN
      return min_;
    }
    if (p >= 100.0) {
      return max_;
    }
    const std::int64_t r = rank(p, count_);
    if (r == 1) {
      return min_;
    }
    if (r == count_) {
      return max_;
    }
    std::int64_t seen = 0;
    for (int b = 0; b < kBucketCount; ++b) {
      seen += counts_[static_cast<std::size_t>(b)];
      if (seen >= r) {
        if (b == kSaturationBucket) {
          return max_;
        }
        return std::clamp(bucket_upper(b), min_, max_);
      }
    }
    return max_;  // unreachable: the counts add up to count_
  }

  // Samples in bucket b (see bucket_of()); 0 for b outside [0, kBucketCount).
  std::int64_t count_in_bucket(int b) const noexcept {
    return b < 0 || b >= kBucketCount ? 0 : counts_[static_cast<std::size_t>(b)];
  }

  // Samples in [2^k, 2^(k+1)) ns; k = 0 means [0, 2). 0 for k outside [0, kLog2Buckets).
  std::int64_t count_in_log2_bucket(int k) const noexcept {
    if (k < 0 || k >= kLog2Buckets) {
      return 0;
    }
    if (k == 0) {
      return counts_[0] + counts_[1];
    }
    if (k < kSubBucketBits) {  // exact buckets [2^k, 2^(k+1))
      std::int64_t n = 0;
      for (int b = 1 << k; b < (2 << k); ++b) {
        n += counts_[static_cast<std::size_t>(b)];
      }
      return n;
    }
    std::int64_t n = 0;
    const int first = (k - kSubBucketBits + 1) * kSubBuckets;
    for (int b = first; b < first + kSubBuckets; ++b) {
      n += counts_[static_cast<std::size_t>(b)];
    }
    return n;
  }

  // In place: no 19 KB temporary on the caller's stack.
  void clear() noexcept {
    counts_.fill(0);
    count_ = 0;
    min_ = 0;
    max_ = 0;
    sum_ = 0;
  }

  // Afterwards this histogram equals one that recorded both sample sets.
  void merge(const LatencyHistogram& other) noexcept {
    if (other.count_ == 0) {
      return;
    }
    for (std::size_t b = 0; b < counts_.size(); ++b) {
      counts_[b] += other.counts_[b];
    }
    if (count_ == 0) {
      min_ = other.min_;
      max_ = other.max_;
    } else {
      min_ = std::min(min_, other.min_);
      max_ = std::max(max_, other.max_);
    }
    count_ += other.count_;
    sum_ += other.sum_;
  }

  // The bucket a value >= 0 falls in, and the largest value that bucket holds (inclusive upper
  // edge; INT64_MAX for the saturation bucket). Public for tests and for reports that want finer
  // bins.
  static constexpr int bucket_of(std::int64_t v) noexcept {
    if (v < kSubBuckets) {
      return static_cast<int>(v < 0 ? 0 : v);
    }
    const auto u = static_cast<std::uint64_t>(v);
    const int e = static_cast<int>(std::bit_width(u)) - 1;  // floor(log2 v), >= 6
    if (e >= kMaxLog2) {
      return kSaturationBucket;
    }
    const int shift = e - kSubBucketBits;
    const int sub = static_cast<int>((u >> shift) & (kSubBuckets - 1));
    return (shift + 1) * kSubBuckets + sub;
  }
  static constexpr std::int64_t bucket_upper(int b) noexcept {
    if (b < kSubBuckets) {
      return b;
    }
    if (b >= kSaturationBucket) {
      return std::numeric_limits<std::int64_t>::max();
    }
    const int shift = b / kSubBuckets - 1;  // bucket width 2^shift
    const std::int64_t lower = static_cast<std::int64_t>(kSubBuckets + b % kSubBuckets) << shift;
    return lower + (std::int64_t{1} << shift) - 1;
  }

 private:
  __extension__ using Sum = unsigned __int128;  // GCC/Clang extension; see the mean note above

  // ceil(p / 100 · n) with p in (0, 100) rounded to micro-percent; exact in 128-bit integers.
  static std::int64_t rank(double p, std::int64_t n) noexcept {
    constexpr std::int64_t kScale = 100'000'000;  // 100 % in units of 1e-6 %
    const auto micro = static_cast<Sum>(std::llround(p * 1e6));
    const Sum r = (micro * static_cast<Sum>(n) + (kScale - 1)) / kScale;
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(r), 1, n);
  }

  std::array<std::int64_t, kBucketCount> counts_{};
  std::int64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  Sum sum_ = 0;
};

}  // namespace orbit::fw
