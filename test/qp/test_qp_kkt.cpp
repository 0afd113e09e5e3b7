// KKT conditions on many random problems, ordinary and degenerate.
#include <gtest/gtest.h>

#include "qp_test_util.hpp"

namespace qp = orbit::control::qp;
using qp::testing::Kkt;

namespace {

constexpr double kKktTol = 1e-9;

TEST(QpKkt, BenchmarkFamilyAndSequenceSolveToKkt) {
  qp::testing::BenchSolver solver;
  qp::testing::BenchQp p;
  qp::bench::BenchProblem b;
  qp::bench::ColdFamily family;
  qp::Settings s;
  int max_active = 0;
  long active_sum = 0;
  for (int k = 0; k < qp::bench::kColdCount; ++k) {
    family.next(b);
    qp::testing::to_problem(b, p);
    const auto& r = solver.solve(p, s);
    ASSERT_EQ(r.status, qp::Status::optimal) << "problem " << k;
    const Kkt e = qp::testing::kkt(p, r);
    ASSERT_LE(e.worst(), kKktTol) << "problem " << k;
    max_active = std::max(max_active, r.n_active);
    active_sum += r.n_active;
  }
  // qp-benchmark.md: 1.25 active inequalities/bounds on average, at most 4.
  EXPECT_NEAR(static_cast<double>(active_sum) / qp::bench::kColdCount, 1.25, 0.005);
  EXPECT_EQ(max_active, 4);
}

TEST(QpKkt, HundredThousandRandomProblems) {
  using Solver = qp::Solver<8, 6, 30>;
  Solver solver;
  Solver::ProblemType p;
  Eigen::Matrix<double, 8, 1> x0;
  qp::testing::RandomProblems gen(12345);
  qp::Settings s;
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    // Mostly the controller's class; sometimes the full row capacity.
    const int n_eq = gen.integer(0, 6);
    const int n_in = gen.chance(0.1) ? 30 : gen.integer(0, 10);
    gen.fill(p, n_eq, n_in, x0);
    const auto& r = solver.solve(p, s);
    ASSERT_EQ(r.status, qp::Status::optimal) << "problem " << k;
    const Kkt e = qp::testing::kkt(p, r);
    ASSERT_LE(e.worst(), kKktTol) << "problem " << k << " st " << e.stationarity << " pr "
                                  << e.primal << " du " << e.dual << " co " << e.complementarity;
    worst = std::max(worst, e.worst());
  }
  RecordProperty("worst_scaled_kkt", std::to_string(worst));
}

// Degenerate problems: duplicate rows, rows that are combinations of others, fixed variables, and
// more than n constraints active at the known solution x0.
TEST(QpKkt, DegenerateProblems) {
  constexpr int N = 8;
  using Solver = qp::Solver<N, 8, 24>;
  using Vec = Eigen::Matrix<double, N, 1>;
  Solver solver;
  Solver::ProblemType p;
  Vec x0;
  qp::testing::RandomProblems gen(777);
  qp::Settings s;
  for (int k = 0; k < 20000; ++k) {
    const int kind = k % 4;
    if (kind == 0) {
      // Duplicates and combinations of rows and of equalities (consistent).
      gen.fill(p, gen.integer(1, 4), gen.integer(2, 8), x0);
      const int n_in = p.n_in;
      for (int extra = 0; extra < 6 && p.n_in < 24; ++extra) {
        const int a = gen.integer(0, n_in - 1), b = gen.integer(0, n_in - 1);
        const double wa = gen.chance(0.5) ? 1.0 : gen.uniform(0.2, 2.0);
        const double wb = gen.chance(0.5) ? 0.0 : gen.uniform(0.0, 1.0);
        p.A.row(p.n_in) = wa * p.A.row(a) + wb * p.A.row(b);
        const double ax = p.A.row(p.n_in).dot(x0);
        p.lower(p.n_in) = gen.chance(0.5) ? -qp::kInf : ax - gen.uniform(0.0, 0.3);
        p.upper(p.n_in) = ax + (gen.chance(0.3) ? 0.0 : gen.uniform(0.0, 0.3));
        ++p.n_in;
      }
      const int n_eq = p.n_eq;
      for (int extra = 0; extra < 2; ++extra) {
        const int a = gen.integer(0, n_eq - 1), b = gen.integer(0, n_eq - 1);
        p.Aeq.row(p.n_eq) = p.Aeq.row(a) - 0.5 * p.Aeq.row(b);
        p.beq(p.n_eq) = p.Aeq.row(p.n_eq).dot(x0);
        ++p.n_eq;
      }
    } else if (kind == 1) {
      // Fixed variables lb = ub and equality-like rows lower = upper.
      gen.fill(p, gen.integer(0, 3), gen.integer(2, 10), x0);
      for (int i = 0; i < N; ++i) {
        if (gen.chance(0.4)) {
          p.lb(i) = p.ub(i) = x0(i);
        }
      }
      for (int r = 0; r < p.n_in; ++r) {
        if (gen.chance(0.3)) {
          p.lower(r) = p.upper(r) = p.A.row(r).dot(x0);
        }
      }
    } else {
      // x0 is the solution with 10..24 rows through it (more than n = 8), some with zero
      // multiplier: f = -H x0 - Σ y_i a_i with y_i ≥ 0 for the rows' upper sides.
      gen.fill(p, gen.integer(0, 3), 0, x0);
      p.n_in = gen.integer(10, 24);
      Vec g = p.H * x0;
      for (int r = 0; r < p.n_in; ++r) {
        for (int c = 0; c < N; ++c) {
          p.A(r, c) = gen.uniform(-1.0, 1.0);
        }
        if (kind == 3 && r >= 2 && gen.chance(0.3)) {
          p.A.row(r) = p.A.row(r - 1) + p.A.row(r - 2);
        }
        const double ax = p.A.row(r).dot(x0);
        p.upper(r) = ax;
        p.lower(r) = gen.chance(0.5) ? -qp::kInf : ax - gen.uniform(0.1, 1.0);
        const double y = gen.chance(0.3) ? 0.0 : gen.uniform(0.0, 2.0);
        g += y * p.A.row(r).transpose();
      }
      for (int e = 0; e < p.n_eq; ++e) {
        g += gen.uniform(-1.0, 1.0) * p.Aeq.row(e).transpose();
      }
      p.f = -g;
      for (int i = 0; i < N; ++i) {
        p.lb(i) = gen.chance(0.3) ? x0(i) : x0(i) - gen.uniform(0.1, 1.0);
        p.ub(i) = x0(i) + gen.uniform(0.1, 1.0);
      }
    }
    const auto& r = solver.solve(p, s);
    ASSERT_EQ(r.status, qp::Status::optimal) << "problem " << k << " kind " << kind;
    const Kkt e = qp::testing::kkt(p, r);
    ASSERT_LE(e.worst(), kKktTol) << "problem " << k << " kind " << kind << " st " << e.stationarity
                                  << " pr " << e.primal << " du " << e.dual << " co "
                                  << e.complementarity;
    if (kind >= 2) {
      // Strictly convex: the solution is unique, and it is x0 by construction.
      ASSERT_LE((r.x - x0).cwiseAbs().maxCoeff(), 1e-9) << "problem " << k;
    }
  }
}

}  // namespace
