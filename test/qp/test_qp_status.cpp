// Infeasible problems, invalid input, the iteration cap, warm start and allocation-freedom.
#include <gtest/gtest.h>

#include <string>

#include "orbit/test/allocation_counter.hpp"
#include "qp_test_util.hpp"

namespace qp = orbit::control::qp;

namespace {

using Solver = qp::Solver<8, 6, 12>;
using Vec = Eigen::Matrix<double, 8, 1>;

bool all_finite(const Vec& x) {
  return x.allFinite();
}

TEST(QpInfeasible, ContradictoryRowsEmptyBoxesAndInconsistentEqualities) {
  Solver solver;
  Solver::ProblemType p;
  Vec x0;
  qp::testing::RandomProblems gen(99);
  qp::Settings s;
  int counts[6] = {};
  for (int k = 0; k < 6000; ++k) {
    const int kind = k % 6;
    gen.fill(p, gen.integer(0, 3), gen.integer(0, 8), x0);
    switch (kind) {
      case 0: {  // a·x ≤ c and a·x ≥ c + δ on two different rows
        const int r = p.n_in++;
        for (int c = 0; c < 8; ++c) {
          p.A(r, c) = gen.uniform(-1.0, 1.0);
        }
        const double c0 = gen.uniform(-1.0, 1.0);
        p.lower(r) = -qp::kInf;
        p.upper(r) = c0;
        const int r2 = p.n_in++;
        p.A.row(r2) = gen.uniform(0.1, 3.0) * p.A.row(r);
        p.lower(r2) =
            p.A.row(r2).dot(p.A.row(r)) / p.A.row(r).squaredNorm() * c0 + gen.uniform(1e-6, 1.0);
        p.upper(r2) = qp::kInf;
        break;
      }
      case 1: {  // a row that no point of the box can reach
        for (int i = 0; i < 8; ++i) {
          p.lb(i) = x0(i) - gen.uniform(0.1, 1.0);
          p.ub(i) = x0(i) + gen.uniform(0.1, 1.0);
        }
        const int r = p.n_in++;
        double reach = 0.0;
        for (int c = 0; c < 8; ++c) {
          p.A(r, c) = gen.uniform(-1.0, 1.0);
          reach += p.A(r, c) > 0 ? p.A(r, c) * p.ub(c) : p.A(r, c) * p.lb(c);
        }
        p.lower(r) = reach + gen.uniform(1e-6, 0.5);
        p.upper(r) = qp::kInf;
        break;
      }
      case 2: {  // an equality outside the box
        for (int i = 0; i < 8; ++i) {
          p.lb(i) = x0(i) - gen.uniform(0.1, 1.0);
          p.ub(i) = x0(i) + gen.uniform(0.1, 1.0);
        }
        const int e = p.n_eq++;
        double reach = 0.0;
        for (int c = 0; c < 8; ++c) {
          p.Aeq(e, c) = gen.uniform(-1.0, 1.0);
          reach += p.Aeq(e, c) < 0 ? p.Aeq(e, c) * p.ub(c) : p.Aeq(e, c) * p.lb(c);
        }
        p.beq(e) = reach - gen.uniform(1e-6, 0.5);
        break;
      }
      case 3: {  // a duplicated equality with another right-hand side
        if (p.n_eq == 0) {
          p.n_eq = 1;
          for (int c = 0; c < 8; ++c) {
            p.Aeq(0, c) = gen.uniform(-1.0, 1.0);
          }
          p.beq(0) = p.Aeq.row(0).dot(x0);
        }
        const int e = p.n_eq++;
        const double w = gen.uniform(0.5, 2.0);
        p.Aeq.row(e) = w * p.Aeq.row(0);
        p.beq(e) = w * p.beq(0) + gen.uniform(1e-6, 1.0) * (gen.chance(0.5) ? 1 : -1);
        break;
      }
      case 4: {  // box and a fixed variable contradict a row through other variables only
        const int i = gen.integer(0, 7);
        p.lb(i) = p.ub(i) = x0(i);
        const int r = p.n_in++;
        p.A.row(r).setZero();
        p.A(r, i) = 1.0;
        p.lower(r) = x0(i) + gen.uniform(1e-6, 1.0);
        p.upper(r) = qp::kInf;
        break;
      }
      case 5: {  // rows whose positive combination is 0 ≥ δ (Farkas), no bounds at all
        p.n_in = 0;
        p.n_eq = 0;
        for (int i = 0; i < 8; ++i) {
          p.lb(i) = -qp::kInf;
          p.ub(i) = qp::kInf;
        }
        const int m = gen.integer(2, 6);
        Vec sum = Vec::Zero();
        double bsum = 0.0;
        for (int r = 0; r < m - 1; ++r) {
          for (int c = 0; c < 8; ++c) {
            p.A(r, c) = gen.uniform(-1.0, 1.0);
          }
          p.upper(r) = gen.uniform(-1.0, 1.0);
          p.lower(r) = -qp::kInf;
          sum += p.A.row(r).transpose();
          bsum += p.upper(r);
        }
        // a_m = -Σ a_r with a_m·x ≤ -Σ b_r - δ: adding all rows gives 0 ≤ -δ.
        p.A.row(m - 1) = -sum.transpose();
        p.upper(m - 1) = -bsum - gen.uniform(1e-3, 1.0);
        p.lower(m - 1) = -qp::kInf;
        p.n_in = m;
        break;
      }
    }
    const auto& r = solver.solve(p, s);
    ASSERT_EQ(r.status, qp::Status::infeasible) << "problem " << k << " kind " << kind;
    ASSERT_TRUE(all_finite(r.x));
    ++counts[kind];
  }
  for (int c : counts) {
    EXPECT_EQ(c, 1000);
  }
}

Solver::ProblemType valid_problem() {
  Solver::ProblemType p;
  Vec x0;
  qp::testing::RandomProblems gen(5);
  gen.fill(p, 2, 5, x0);
  return p;
}

TEST(QpInvalid, EveryKindOfBadInputIsReportedAndXStaysFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = qp::kInf;
  struct Case {
    const char* what;
    void (*apply)(Solver::ProblemType&);
  };
  static double bad;  // the poison value of the current pass
  const Case cases[] = {
      {"H", [](Solver::ProblemType& p) { p.H(3, 2) = p.H(2, 3) = bad; }},
      {"H diag", [](Solver::ProblemType& p) { p.H(0, 0) = bad; }},
      {"f", [](Solver::ProblemType& p) { p.f(4) = bad; }},
      {"Aeq", [](Solver::ProblemType& p) { p.Aeq(1, 7) = bad; }},
      {"beq", [](Solver::ProblemType& p) { p.beq(0) = bad; }},
      {"A", [](Solver::ProblemType& p) { p.A(4, 0) = bad; }},
  };
  Solver solver;
  qp::Settings s;
  for (double poison : {nan, inf, -inf}) {
    bad = poison;
    for (const Case& c : cases) {
      Solver::ProblemType p = valid_problem();
      c.apply(p);
      const auto& r = solver.solve(p, s);
      EXPECT_EQ(r.status, qp::Status::invalid_input) << c.what << " = " << poison;
      EXPECT_TRUE(all_finite(r.x));
      EXPECT_EQ(r.iterations, 0);
    }
  }
  const auto expect_invalid = [&](const Solver::ProblemType& p, const std::string& what) {
    const auto& r = solver.solve(p, s);
    EXPECT_EQ(r.status, qp::Status::invalid_input) << what;
    EXPECT_TRUE(all_finite(r.x)) << what;
  };
  Solver::ProblemType p = valid_problem();
  p.lower(1) = nan;
  expect_invalid(p, "lower NaN");
  p = valid_problem();
  p.upper(2) = nan;
  expect_invalid(p, "upper NaN");
  p = valid_problem();
  p.lower(3) = p.upper(3) + 1e-9;
  expect_invalid(p, "lower > upper");
  p = valid_problem();
  p.lower(0) = inf;
  expect_invalid(p, "lower = +inf");
  p = valid_problem();
  p.upper(0) = -inf;
  expect_invalid(p, "upper = -inf");
  p = valid_problem();
  p.lb(5) = p.ub(5) + 1.0;
  expect_invalid(p, "lb > ub");
  p = valid_problem();
  p.ub(6) = nan;
  expect_invalid(p, "ub NaN");
  p = valid_problem();
  p.H = -p.H;
  expect_invalid(p, "H negative definite");
  p = valid_problem();
  {
    Eigen::Matrix<double, 8, 8> m = Eigen::Matrix<double, 8, 8>::Random();
    m.row(7).setZero();
    p.H = m.transpose() * m;  // rank 7
  }
  expect_invalid(p, "H singular");
  p = valid_problem();
  p.H(0, 1) = p.H(1, 0) = 10.0 * std::sqrt(p.H(0, 0) * p.H(1, 1));
  expect_invalid(p, "H indefinite");
  p = valid_problem();
  p.n_eq = 7;
  expect_invalid(p, "n_eq above capacity");
  p = valid_problem();
  p.n_in = -1;
  expect_invalid(p, "n_in negative");
  p = valid_problem();
  p.n_in = 13;
  expect_invalid(p, "n_in above capacity");

  // Unused rows beyond n_in/n_eq are never read, whatever they hold.
  p = valid_problem();
  p.A(11, 3) = nan;
  p.lower(11) = inf;
  p.Aeq(5, 0) = nan;
  EXPECT_EQ(solver.solve(p, s).status, qp::Status::optimal);
}

// Iterations are counted exactly and the cap is never exceeded; on iteration_limit the flag tells
// the truth about x.
TEST(QpIterationCap, CapIsRespectedExactly) {
  qp::testing::BenchSolver solver;
  qp::testing::BenchQp p;
  qp::bench::BenchProblem b;
  qp::bench::ColdFamily family;
  qp::Settings s;
  int limited = 0, max_needed = 0;
  for (int k = 0; k < 300; ++k) {
    family.next(b);
    qp::testing::to_problem(b, p);
    s.max_iterations = 1000;
    const int needed = solver.solve(p, s).iterations;
    ASSERT_EQ(solver.result().status, qp::Status::optimal);
    max_needed = std::max(max_needed, needed);
    // A negative cap acts as 0; a problem needing no iteration is optimal under any cap.
    for (int cap = needed > 0 ? -1 : 0; cap <= needed; ++cap) {
      s.max_iterations = cap;
      const auto& r = solver.solve(p, s);
      if (cap < needed) {
        ASSERT_EQ(r.status, qp::Status::iteration_limit) << k << " cap " << cap;
        ASSERT_EQ(r.iterations, std::max(cap, 0));
        ASSERT_TRUE(all_finite(r.x));
        const bool feasible = qp::testing::kkt(p, r).primal <= 1e-9;
        // The flag uses the solver's tolerance (1e-11 · (1+|b|)); the test's is looser.
        if (r.primal_feasible) {
          ASSERT_TRUE(feasible) << k << " cap " << cap;
        }
        limited += 1;
      } else {
        ASSERT_EQ(r.status, qp::Status::optimal);
        ASSERT_EQ(r.iterations, needed);
        ASSERT_TRUE(r.primal_feasible);
      }
    }
  }
  EXPECT_GT(limited, 300);
  EXPECT_GE(max_needed, 3);
}

// The drifting sequence: warm-started answers equal cold ones, in fewer iterations.
TEST(QpWarmStart, DriftingSequenceSameAnswersFewerIterations) {
  const qp::bench::WarmSequence seq;
  qp::testing::BenchSolver cold, warm;
  qp::testing::BenchQp p;
  qp::bench::BenchProblem b;
  qp::Settings cold_settings, warm_settings;
  warm_settings.warm_start = true;
  long cold_iters = 0, warm_iters = 0;
  int changes = 0;
  std::array<qp::ActiveSide, 6> last_rows{};
  std::array<qp::ActiveSide, 8> last_bounds{};
  for (int t = 0; t < qp::bench::kWarmSteps; ++t) {
    seq.step(t, b);
    qp::testing::to_problem(b, p);
    const auto& rc = cold.solve(p, cold_settings);
    const auto& rw = warm.solve(p, warm_settings);
    ASSERT_EQ(rc.status, qp::Status::optimal);
    ASSERT_EQ(rw.status, qp::Status::optimal);
    ASSERT_LE((rc.x - rw.x).cwiseAbs().maxCoeff(), 1e-9) << "step " << t;
    ASSERT_LE(qp::testing::kkt(p, rw).worst(), 1e-9) << "step " << t;
    cold_iters += rc.iterations;
    warm_iters += rw.iterations;
    std::array<qp::ActiveSide, 6> rows{};
    std::copy_n(rw.row_active.begin(), 6, rows.begin());
    if (t > 0 && (rows != last_rows || rw.bound_active != last_bounds)) {
      ++changes;
    }
    last_rows = rows;
    last_bounds = rw.bound_active;
  }
  EXPECT_LT(warm_iters, cold_iters / 4);
  // qp-benchmark.md: the active set changes on 62 of 999 steps.
  EXPECT_EQ(changes, 62);
  RecordProperty("cold_iterations", std::to_string(cold_iters));
  RecordProperty("warm_iterations", std::to_string(warm_iters));
}

// Warm start survives rows that disappear or lose the active side between solves.
TEST(QpWarmStart, StaleActiveSetIsHarmless) {
  Solver warm, cold;
  Solver::ProblemType p;
  Vec x0;
  qp::testing::RandomProblems gen(31);
  qp::Settings ws, cs;
  ws.warm_start = true;
  for (int k = 0; k < 5000; ++k) {
    gen.fill(p, gen.integer(0, 4), gen.integer(0, 12), x0);
    p.f *= 3.0;
    const auto& rw = warm.solve(p, ws);
    const auto& rc = cold.solve(p, cs);
    ASSERT_EQ(rw.status, qp::Status::optimal) << k;
    ASSERT_EQ(rc.status, qp::Status::optimal) << k;
    ASSERT_LE((rw.x - rc.x).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
}

TEST(QpAllocation, SolveNeverAllocates) {
  ASSERT_STRNE(orbit::test::allocation_counting_mechanism(), "none");
  qp::testing::BenchSolver solver;
  qp::testing::BenchQp p;
  qp::bench::BenchProblem b;
  qp::bench::ColdFamily family;
  qp::Settings s;
  long allocations = 0;
  for (int k = 0; k < 200; ++k) {
    family.next(b);
    qp::testing::to_problem(b, p);
    s.warm_start = (k % 2) == 1;
    orbit::test::AllocationCounter counter;
    const auto& r = solver.solve(p, s);
    allocations += counter.allocations() + counter.deallocations();
    ASSERT_EQ(r.status, qp::Status::optimal);
  }
  EXPECT_EQ(allocations, 0);
  {  // and the counter does see an allocation here, so the zero above means something
    orbit::test::AllocationCounter counter;
    auto* heap_solver = new qp::testing::BenchSolver;
    asm volatile("" : : "g"(heap_solver) : "memory");
    delete heap_solver;
    EXPECT_EQ(counter.allocations(), 1);
  }
}

}  // namespace
