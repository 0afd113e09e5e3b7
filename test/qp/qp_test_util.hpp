// Shared helpers for the QP tests: random problems, the benchmark family as Problem, KKT residuals.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include "orbit/control/qp/bench_problem.hpp"
#include "orbit/control/qp/solver.hpp"

namespace orbit::control::qp::testing {

using bench::BenchQp;
using bench::to_problem;
using BenchSolver = Solver<bench::kN, bench::kMaxEq, bench::kMaxIn>;

// Scaled KKT residuals; each is dimensionless and should be ~1e-15 for an exact solve.
struct Kkt {
  double stationarity = 0.0;
  double primal = 0.0;
  double dual = 0.0;
  double complementarity = 0.0;
  double worst() const { return std::max({stationarity, primal, dual, complementarity}); }
};

template <int N, int ME, int MI>
Kkt kkt(const Problem<N, ME, MI>& p, const Result<N, ME, MI>& r) {
  using Vec = Eigen::Matrix<double, N, 1>;
  Kkt k;
  const Vec& x = r.x;
  // H is symmetric in every test problem; use the full matrix as an independent check.
  Vec g = p.H * x + p.f;
  double scale = 1.0 + (p.H * x).cwiseAbs().maxCoeff() + p.f.cwiseAbs().maxCoeff();
  for (int e = 0; e < p.n_eq; ++e) {
    const Vec c = p.Aeq.row(e).transpose() * r.y_eq(e);
    g += c;
    scale = std::max(scale, 1.0 + c.cwiseAbs().maxCoeff());
    const double res = std::abs(p.Aeq.row(e).dot(x) - p.beq(e));
    k.primal = std::max(k.primal, res / (1.0 + std::abs(p.beq(e))));
  }
  const auto side = [&](double y, double value, double lo, double up) {
    // y > 0 pushes against the upper side, y < 0 against the lower one.
    const double yp = std::max(y, 0.0), ym = std::max(-y, 0.0);
    if (std::isfinite(lo)) {
      k.primal = std::max(k.primal, (lo - value) / (1.0 + std::abs(lo)));
    }
    if (std::isfinite(up)) {
      k.primal = std::max(k.primal, (value - up) / (1.0 + std::abs(up)));
    }
    if (!std::isfinite(up)) {
      k.dual = std::max(k.dual, yp / scale);
    }
    if (!std::isfinite(lo)) {
      k.dual = std::max(k.dual, ym / scale);
    }
    if (std::isfinite(up)) {
      k.complementarity = std::max(k.complementarity, yp * std::abs(up - value) / scale);
    }
    if (std::isfinite(lo)) {
      k.complementarity = std::max(k.complementarity, ym * std::abs(value - lo) / scale);
    }
  };
  for (int i = 0; i < p.n_in; ++i) {
    const Vec c = p.A.row(i).transpose() * r.y_in(i);
    g += c;
    scale = std::max(scale, 1.0 + c.cwiseAbs().maxCoeff());
  }
  for (int i = 0; i < N; ++i) {
    g(i) += r.y_bound(i);
    scale = std::max(scale, 1.0 + std::abs(r.y_bound(i)));
  }
  for (int i = 0; i < p.n_in; ++i) {
    side(r.y_in(i), p.A.row(i).dot(x), p.lower(i), p.upper(i));
  }
  for (int i = 0; i < N; ++i) {
    side(r.y_bound(i), x(i), p.lb(i), p.ub(i));
  }
  for (int i = p.n_in; i < MI; ++i) {
    k.dual = std::max(k.dual, std::abs(r.y_in(i)));
  }
  k.stationarity = g.cwiseAbs().maxCoeff() / scale;
  return k;
}

// Random strictly convex problems of the controller's class: x0 is feasible by construction.
// Rows are double-sided, one-sided or (rarely) equality-like; bounds may be absent on a side.
class RandomProblems {
 public:
  explicit RandomProblems(std::uint64_t seed) : rng_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

  template <int N, int ME, int MI>
  void fill(Problem<N, ME, MI>& p, int n_eq, int n_in, Eigen::Matrix<double, N, 1>& x0) {
    using Mat = Eigen::Matrix<double, N, N>;
    Mat m;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) {
        m(i, j) = uniform(-1.0, 1.0);
      }
    }
    p.H = m.transpose() * m + uniform(0.01, 0.5) * Mat::Identity();
    for (int i = 0; i < N; ++i) {
      p.f(i) = uniform(-2.0, 2.0);
      x0(i) = uniform(-0.5, 0.5);
    }
    p.n_eq = n_eq;
    p.n_in = n_in;
    for (int e = 0; e < n_eq; ++e) {
      for (int k = 0; k < N; ++k) {
        p.Aeq(e, k) = uniform(-1.0, 1.0);
      }
      p.beq(e) = p.Aeq.row(e).dot(x0);
    }
    for (int r = 0; r < n_in; ++r) {
      for (int k = 0; k < N; ++k) {
        p.A(r, k) = uniform(-1.0, 1.0);
      }
      const double ax = p.A.row(r).dot(x0);
      const int kind = integer(0, 9);
      p.lower(r) = kind <= 2 ? -kInf : ax - uniform(0.0, 1.0);
      p.upper(r) = (kind >= 3 && kind <= 4) ? kInf : ax + uniform(0.0, 1.0);
      if (kind == 9) {
        p.lower(r) = p.upper(r) = ax;  // equality-like row
      }
    }
    for (int i = 0; i < N; ++i) {
      const int kind = integer(0, 9);
      p.lb(i) = kind == 0 ? -kInf : x0(i) - uniform(0.05, 1.0);
      p.ub(i) = kind == 1 ? kInf : x0(i) + uniform(0.05, 1.0);
      if (kind == 2) {
        p.lb(i) = p.ub(i) = x0(i);  // fixed variable
      }
    }
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace orbit::control::qp::testing
