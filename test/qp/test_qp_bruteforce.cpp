// Against exact enumeration of active sets on small problems (n ≤ 5): the optimum of a strictly
// convex QP is the minimizer over the affine set of some independent subset of its active
// constraints, so the best primal-feasible candidate among all subsets is the solution. Each
// candidate's KKT system is solved by plain Gaussian elimination.
#include <gtest/gtest.h>

#include "qp_test_util.hpp"

namespace qp = orbit::control::qp;

namespace {

template <int N, int ME, int MI>
class BruteForce {
 public:
  using P = qp::Problem<N, ME, MI>;
  using Vec = Eigen::Matrix<double, N, 1>;
  static constexpr int kMax = N + ME + N;

  // Returns false if no candidate is feasible.
  bool solve(const P& p, Vec& best) {
    p_ = &p;
    found_ = false;
    best_obj_ = qp::kInf;
    n_groups_ = p.n_in + N;
    recurse(0, 0);
    best = best_;
    return found_;
  }

 private:
  void recurse(int group, int active) {
    if (group == n_groups_) {
      evaluate();
      return;
    }
    double lo, up;
    bounds_of(group, lo, up);
    side_[group] = 0;
    recurse(group + 1, active);
    if (active + p_->n_eq >= N) {
      return;
    }
    if (std::isfinite(lo)) {
      side_[group] = 1;
      recurse(group + 1, active + 1);
    }
    if (std::isfinite(up) && up != lo) {
      side_[group] = 2;
      recurse(group + 1, active + 1);
    }
    side_[group] = 0;
  }

  void bounds_of(int group, double& lo, double& up) const {
    if (group < p_->n_in) {
      lo = p_->lower(group);
      up = p_->upper(group);
    } else {
      lo = p_->lb(group - p_->n_in);
      up = p_->ub(group - p_->n_in);
    }
  }

  // Gaussian elimination with partial pivoting on plain arrays (fast even in Debug builds, and
  // independent of the solver's Cholesky/Givens machinery). False if the system is singular.
  static bool solve_dense(double (&k)[kMax][kMax + 1], int size, double* sol) {
    double scale = 0.0;
    for (int i = 0; i < size; ++i) {
      for (int j = 0; j < size; ++j) {
        scale = std::max(scale, std::abs(k[i][j]));
      }
    }
    for (int c = 0; c < size; ++c) {
      int piv = c;
      for (int i = c + 1; i < size; ++i) {
        if (std::abs(k[i][c]) > std::abs(k[piv][c])) {
          piv = i;
        }
      }
      if (std::abs(k[piv][c]) <= 1e-11 * scale) {
        return false;
      }
      if (piv != c) {
        for (int j = c; j <= size; ++j) {
          std::swap(k[c][j], k[piv][j]);
        }
      }
      for (int i = c + 1; i < size; ++i) {
        const double m = k[i][c] / k[c][c];
        if (m == 0.0) {
          continue;
        }
        for (int j = c; j <= size; ++j) {
          k[i][j] -= m * k[c][j];
        }
      }
    }
    for (int i = size - 1; i >= 0; --i) {
      double t = k[i][size];
      for (int j = i + 1; j < size; ++j) {
        t -= k[i][j] * sol[j];
      }
      sol[i] = t / k[i][i];
    }
    return true;
  }

  void evaluate() {
    const P& p = *p_;
    int m = p.n_eq;
    for (int g = 0; g < n_groups_; ++g) {
      m += side_[g] != 0;
    }
    const int size = N + m;
    // [H Cᵀ; C 0] [x; λ] = [−f; c], C = equality rows and the chosen sides.
    double k[kMax][kMax + 1] = {};
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) {
        k[i][j] = p.H(i, j);
      }
      k[i][size] = -p.f(i);
    }
    int row = N;
    const auto put_row = [&](const double* a, double rhs) {
      for (int j = 0; j < N; ++j) {
        k[row][j] = a[j];
        k[j][row] = a[j];
      }
      k[row][size] = rhs;
      ++row;
    };
    double a[N];
    for (int e = 0; e < p.n_eq; ++e) {
      for (int j = 0; j < N; ++j) {
        a[j] = p.Aeq(e, j);
      }
      put_row(a, p.beq(e));
    }
    for (int g = 0; g < n_groups_; ++g) {
      if (side_[g] == 0) {
        continue;
      }
      double lo, up;
      bounds_of(g, lo, up);
      for (int j = 0; j < N; ++j) {
        a[j] = g < p.n_in ? p.A(g, j) : (j == g - p.n_in ? 1.0 : 0.0);
      }
      put_row(a, side_[g] == 1 ? lo : up);
    }
    double sol[kMax];
    if (!solve_dense(k, size, sol)) {
      return;
    }
    Vec x;
    for (int i = 0; i < N; ++i) {
      x(i) = sol[i];
    }
    constexpr double kFeas = 1e-10;
    for (int e = 0; e < p.n_eq; ++e) {
      if (std::abs(p.Aeq.row(e).dot(x) - p.beq(e)) > kFeas) {
        return;
      }
    }
    for (int i = 0; i < p.n_in; ++i) {
      const double ax = p.A.row(i).dot(x);
      if (ax < p.lower(i) - kFeas || ax > p.upper(i) + kFeas) {
        return;
      }
    }
    for (int i = 0; i < N; ++i) {
      if (x(i) < p.lb(i) - kFeas || x(i) > p.ub(i) + kFeas) {
        return;
      }
    }
    const double obj = 0.5 * x.dot(p.H * x) + p.f.dot(x);
    if (obj < best_obj_) {
      best_obj_ = obj;
      best_ = x;
      found_ = true;
    }
  }

  const P* p_ = nullptr;
  int n_groups_ = 0;
  int side_[MI + N] = {};
  bool found_ = false;
  double best_obj_ = 0.0;
  Vec best_ = Vec::Zero();
};

template <int N>
void run_brute_force(int count, std::uint64_t seed) {
  constexpr int kMe = 2, kMi = 4;
  using S = qp::Solver<N, kMe, kMi>;
  S solver;
  typename S::ProblemType p;
  Eigen::Matrix<double, N, 1> x0, x_ref;
  BruteForce<N, kMe, kMi> brute;
  qp::testing::RandomProblems gen(seed);
  qp::Settings s;
  int with_active = 0;
  for (int k = 0; k < count; ++k) {
    gen.fill(p, gen.integer(0, std::min(2, N - 1)), gen.integer(0, 4), x0);
    // Shift the unconstrained optimum outside the feasible set more often than not.
    p.f *= gen.uniform(0.5, 4.0);
    // Fewer finite bounds keep the enumeration small.
    for (int i = 0; i < N; ++i) {
      if (gen.chance(0.5)) {
        p.lb(i) = -qp::kInf;
        p.ub(i) = qp::kInf;
      }
    }
    const auto& r = solver.solve(p, s);
    ASSERT_TRUE(brute.solve(p, x_ref)) << "N " << N << " problem " << k;
    ASSERT_EQ(r.status, qp::Status::optimal) << "N " << N << " problem " << k;
    const double scale = 1.0 + x_ref.cwiseAbs().maxCoeff();
    ASSERT_LE((r.x - x_ref).cwiseAbs().maxCoeff(), 1e-9 * scale) << "N " << N << " problem " << k;
    with_active += r.n_active > 0;
  }
  // Most problems must have active inequalities, or the comparison would prove little.
  EXPECT_GT(with_active, count / 2) << "N " << N;
}

TEST(QpBruteForce, TenThousandSmallProblemsMatchEnumeration) {
  run_brute_force<2>(2500, 1);
  run_brute_force<3>(2500, 2);
  run_brute_force<4>(2500, 3);
  run_brute_force<5>(2500, 4);
}

}  // namespace
