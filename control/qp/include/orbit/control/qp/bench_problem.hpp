// A benchmark-family problem (bench_family.hpp) as the solver's Problem type: the one conversion
// the tests, Google Benchmark and `orbit-qp bench` all use.
#pragma once

#include "orbit/control/qp/bench_family.hpp"
#include "orbit/control/qp/problem.hpp"

namespace orbit::control::qp::bench {

using BenchQp = Problem<kN, kMaxEq, kMaxIn>;

// The family's one-sided rows Ain x ≤ bin become lower = -inf, upper = bin.
inline void to_problem(const BenchProblem& b, BenchQp& p) {
  p.n_eq = b.neq;
  p.n_in = b.nin;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      p.H(i, j) = b.H[i * kN + j];
    }
    p.f(i) = b.f[i];
    p.lb(i) = b.lb[i];
    p.ub(i) = b.ub[i];
  }
  for (int r = 0; r < b.neq; ++r) {
    for (int k = 0; k < kN; ++k) {
      p.Aeq(r, k) = b.Aeq[r * kN + k];
    }
    p.beq(r) = b.beq[r];
  }
  for (int r = 0; r < b.nin; ++r) {
    for (int k = 0; k < kN; ++k) {
      p.A(r, k) = b.Ain[r * kN + k];
    }
    p.lower(r) = -kInf;
    p.upper(r) = b.bin[r];
  }
}

}  // namespace orbit::control::qp::bench
