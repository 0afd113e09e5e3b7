// The benchmark QP family of /work/shared/reference/qp-benchmark.md, generated bit for bit (the
// source is compiled with -ffp-contract=off). No heap: generators keep their state in the object.
#pragma once

#include <cstdint>

namespace orbit::control::qp::bench {

inline constexpr int kN = 8;
inline constexpr int kMaxEq = 6;
inline constexpr int kMaxIn = 10;
inline constexpr int kColdCount = 1000;
inline constexpr int kWarmSteps = 1000;
inline constexpr std::uint64_t kColdSeed = 20240501u;
inline constexpr std::uint64_t kWarmSeed = 777u;
inline constexpr std::uint64_t kColdHash = 0xf9be1e9897750469ull;
inline constexpr std::uint64_t kWarmHash = 0xf9aa269cebf424bfull;

// min ½xᵀHx + fᵀx s.t. Aeq x = beq, Ain x ≤ bin, lb ≤ x ≤ ub; all row-major.
struct BenchProblem {
  int neq = 0;
  int nin = 0;
  double H[kN * kN] = {};
  double f[kN] = {};
  double Aeq[kMaxEq * kN] = {};
  double beq[kMaxEq] = {};
  double Ain[kMaxIn * kN] = {};
  double bin[kMaxIn] = {};
  double lb[kN] = {};
  double ub[kN] = {};
};

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) noexcept : s_(seed) {}
  std::uint64_t next() noexcept;
  double uniform(double a, double b) noexcept;  // a + (b - a) * ((next() >> 11) * 2^-53)

 private:
  std::uint64_t s_;
};

// The raw draw of one problem, before assembly.
struct RawDraw {
  int neq = 0;
  int nin = 0;
  double M[kN * kN] = {};
  double f[kN] = {};
  double x0[kN] = {};
  double Aeq[kMaxEq * kN] = {};
  double Ain[kMaxIn * kN] = {};
  double s[kMaxIn] = {};
  double wl[kN] = {};
  double wu[kN] = {};
};

void draw_raw(SplitMix64& rng, int neq, int nin, RawDraw& raw) noexcept;
void assemble(const RawDraw& raw, BenchProblem& out) noexcept;

// Cold family: 1000 problems from one stream, in order.
class ColdFamily {
 public:
  ColdFamily() noexcept : rng_(kColdSeed) {}
  void next(BenchProblem& out) noexcept;

 private:
  SplitMix64 rng_;
  RawDraw raw_;
};

// Warm sequence: 11 keyframes, step t interpolates keyframes t/100 and t/100 + 1.
class WarmSequence {
 public:
  WarmSequence() noexcept;
  void step(int t, BenchProblem& out) const noexcept;  // t in 0..999

 private:
  RawDraw keys_[11];
};

// FNV-1a-64 over the bytes of H, f, Aeq, beq, Ain, bin, lb, ub (the used rows), chained over
// problems.
class ProblemHash {
 public:
  void add(const BenchProblem& p) noexcept;
  std::uint64_t value() const noexcept { return h_; }

 private:
  void bytes(const double* v, int count) noexcept;
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace orbit::control::qp::bench
