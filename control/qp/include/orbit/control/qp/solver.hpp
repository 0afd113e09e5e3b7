// Dual active-set QP solver of the Goldfarb–Idnani family for small dense strictly convex QPs.
// All storage is inside the object; solve() is noexcept, allocation-free and bounded by the
// caller's iteration cap. The algorithm, the degeneracy handling and the work bounds are in
// control/qp/README.md.
#pragma once

#include <cmath>
#include <cstdint>

#include "orbit/control/qp/problem.hpp"

namespace orbit::control::qp {

namespace detail {
// Fixed-size views of the solver's plain arrays. Eigen maps fixed-size vector expressions onto
// SIMD packets in a fixed, deterministic order; g++ 12 -O3 left the equivalent scalar loops
// (Givens updates of J's columns, the dot products) scalar, as the disassembly showed.
template <int N>
using Vec = Eigen::Matrix<double, N, 1>;
template <int N>
using VecMap = Eigen::Map<Vec<N>>;
template <int N>
using ConstVecMap = Eigen::Map<const Vec<N>>;

// Dot product of two length-N arrays.
template <int N>
inline double dot(const double* a, const double* b) noexcept {
  return ConstVecMap<N>(a).dot(ConstVecMap<N>(b));
}

// (a, b) <- (c a + s b, c b - s a) for two length-N arrays: one Givens rotation of two columns.
template <int N>
inline void rotate(double* a, double* b, double c, double s) noexcept {
  VecMap<N> va(a), vb(b);
  const Vec<N> ta = va;
  va = c * ta + s * vb;
  vb = c * vb - s * ta;
}
}  // namespace detail

template <int N, int ME, int MI>
class Solver {
 public:
  using ProblemType = Problem<N, ME, MI>;
  using ResultType = Result<N, ME, MI>;

  Solver() noexcept = default;

  // Solves `problem`; the returned reference stays valid until the next solve on this object.
  const ResultType& solve(const ProblemType& problem, const Settings& settings) noexcept;

  const ResultType& result() const noexcept { return result_; }
  // Forget the active set that a warm-started solve would start from.
  void clear_warm_start() noexcept { n_warm_ = 0; }

 private:
  // Every one-sided constraint has an id; internally all are written as nᵀx ≥ b.
  //   equality k:        n = Aeq_k,  b = beq_k        (never dropped)
  //   row i, lower side: n = A_i,    b = lower_i
  //   row i, upper side: n = -A_i,   b = -upper_i
  //   bound i, lower:    n = e_i,    b = lb_i
  //   bound i, upper:    n = -e_i,   b = -ub_i
  static constexpr int kRowBase = ME;
  static constexpr int kBoundBase = ME + 2 * MI;
  static constexpr double kPivotTolerance = 1e-14;

  bool valid(const ProblemType& p) const noexcept;
  bool factor(const ProblemType& p) noexcept;
  void normal_in_j(const ProblemType& p, int id, double* d) const noexcept;
  double rhs(const ProblemType& p, int id) const noexcept;
  double slack(const ProblemType& p, int id) const noexcept;
  void rotate_into_r(double* d, int q) noexcept;
  void add_active(const double* d, int id, double u) noexcept;
  void add_equalities(const ProblemType& p, double dep2) noexcept;
  void drop_active(int position) noexcept;
  void mark(int id, bool active) noexcept;
  void primal_dual_from_factor(const ProblemType& p) noexcept;
  bool primal_feasible(const ProblemType& p, double tol) const noexcept;
  const ResultType& finish(const ProblemType& p, Status status, int iterations,
                           double tol) noexcept;
  const ResultType& fail(Status status) noexcept;

  // J = L⁻ᵀ Q (H = L Lᵀ, L⁻¹ N_active = Q [R; 0]); column c of J is j_[c][·].
  double j_[N][N] = {};
  // R upper triangular, column c is r_[c][0..c].
  double r_[N][N] = {};
  // 1 / R's diagonal, computed when a column enters: the triangular solves then multiply instead
  // of divide, which takes the division latency out of their serial dependency chains.
  double r_inv_[N] = {};
  double x_[N] = {};
  double u_[N] = {};  // multipliers (≥ form, ≥ 0 for inequalities) of the active constraints
  int active_[N] = {};
  int q_ = 0;     // active constraints, equalities first
  int q_eq_ = 0;  // active equalities (independent ones)
  std::int8_t row_state_[MI > 0 ? MI : 1] = {};
  std::int8_t bound_state_[N] = {};
  int skipped_eq_[ME > 0 ? ME : 1] = {};  // dependent equalities, checked for consistency
  int n_skipped_eq_ = 0;
  int warm_[N] = {};  // inequality ids active at the end of the previous solve
  int n_warm_ = 0;
  ResultType result_;
};

// ---------------------------------------------------------------------------------------------
// Implementation (header-only: N, ME, MI are compile-time so every inner loop has a fixed bound).

template <int N, int ME, int MI>
bool Solver<N, ME, MI>::valid(const ProblemType& p) const noexcept {
  if (p.n_eq < 0 || p.n_eq > ME || p.n_in < 0 || p.n_in > MI) {
    return false;
  }
  // finite * 0 == 0, while Inf * 0 and NaN * 0 are NaN: sums of such products test every entry.
  // One accumulator per column keeps the loops vectorizable. H's finiteness is left to the
  // Cholesky factorization, whose pivot test fails on any non-finite entry of the lower triangle.
  detail::Vec<N> acc = p.f * 0.0;
  double acc_b = 0.0;
  for (int e = 0; e < p.n_eq; ++e) {
    acc += detail::ConstVecMap<N>(p.Aeq.data() + e * N) * 0.0;
    acc_b += p.beq(e) * 0.0;
  }
  for (int r = 0; r < p.n_in; ++r) {
    acc += detail::ConstVecMap<N>(p.A.data() + r * N) * 0.0;
  }
  const double sum = acc.sum() + acc_b;
  if (!(sum == 0.0)) {
    return false;
  }
  // Sides may be infinite but not NaN, not crossed, and not an impossible ±inf.
  for (int r = 0; r < p.n_in; ++r) {
    const double lo = p.lower(r), up = p.upper(r);
    if (!(lo <= up) || lo == kInf || up == -kInf) {
      return false;
    }
  }
  for (int i = 0; i < N; ++i) {
    const double lo = p.lb(i), up = p.ub(i);
    if (!(lo <= up) || lo == kInf || up == -kInf) {
      return false;
    }
  }
  return true;
}

// Cholesky H = L Lᵀ (lower triangle of H), then J = L⁻ᵀ: column c of J is row c of L⁻¹.
// Computed as H = L̃ D L̃ᵀ (L̃ unit lower triangular, L = L̃ D^½), so that the serial chain from one
// pivot to the next holds a division but no square root; the N square roots are independent of
// each other and overlap. L⁻¹ = D^-½ L̃⁻¹.
template <int N, int ME, int MI>
bool Solver<N, ME, MI>::factor(const ProblemType& p) noexcept {
  // N is a compile-time constant: unrolling the outer loops gives the triangular inner loops
  // constant trip counts, so the whole factorization becomes straight-line code.
  double l[N][N];   // l[i][k] = L̃_ik, k < i
  double ld[N][N];  // ld[i][k] = L̃_ik d_k
  double inv_d[N], inv_sqrt_d[N];
#pragma GCC unroll 64
  for (int j = 0; j < N; ++j) {
    double s = p.H(j, j);
#pragma GCC unroll 64
    for (int k = 0; k < j; ++k) {
      s -= l[j][k] * ld[j][k];
    }
    if (!(s > kPivotTolerance * std::abs(p.H(j, j)))) {
      return false;  // also catches NaN
    }
    inv_d[j] = 1.0 / s;
    inv_sqrt_d[j] = 1.0 / std::sqrt(s);
#pragma GCC unroll 64
    for (int i = j + 1; i < N; ++i) {
      double t = p.H(i, j);
#pragma GCC unroll 64
      for (int k = 0; k < j; ++k) {
        t -= l[i][k] * ld[j][k];
      }
      ld[i][j] = t;
      l[i][j] = t * inv_d[j];
    }
  }
  // L̃ X̃ = I column by column (X̃ unit lower triangular), then row i of L⁻¹ is row i of X̃ times
  // d_i^-½; it goes to j_[i].
  double x[N][N];
  for (int c = 0; c < N; ++c) {
    for (int k = 0; k < N; ++k) {
      j_[c][k] = 0.0;
    }
  }
#pragma GCC unroll 64
  for (int k = 0; k < N; ++k) {
    x[k][k] = 1.0;
    j_[k][k] = inv_sqrt_d[k];
#pragma GCC unroll 64
    for (int i = k + 1; i < N; ++i) {
      double t = l[i][k];
#pragma GCC unroll 64
      for (int m = k + 1; m < i; ++m) {
        t += l[i][m] * x[m][k];
      }
      x[i][k] = -t;
      j_[i][k] = -t * inv_sqrt_d[i];
    }
  }
  return true;
}

// d = Jᵀ n for constraint `id`.
template <int N, int ME, int MI>
void Solver<N, ME, MI>::normal_in_j(const ProblemType& p, int id, double* d) const noexcept {
  if (id < kBoundBase) {
    const double* a;
    double sign = 1.0;
    if (id < kRowBase) {
      a = p.Aeq.data() + id * N;
    } else {
      const int o = id - kRowBase;
      a = p.A.data() + (o >> 1) * N;
      if (o & 1) {
        sign = -1.0;
      }
    }
    for (int c = 0; c < N; ++c) {
      d[c] = sign * detail::dot<N>(j_[c], a);
    }
  } else {
    const int o = id - kBoundBase;
    const int i = o >> 1;
    if (o & 1) {
      for (int c = 0; c < N; ++c) {
        d[c] = -j_[c][i];
      }
    } else {
      for (int c = 0; c < N; ++c) {
        d[c] = j_[c][i];
      }
    }
  }
}

template <int N, int ME, int MI>
double Solver<N, ME, MI>::rhs(const ProblemType& p, int id) const noexcept {
  if (id < kRowBase) {
    return p.beq(id);
  }
  if (id < kBoundBase) {
    const int o = id - kRowBase;
    return (o & 1) ? -p.upper(o >> 1) : p.lower(o >> 1);
  }
  const int o = id - kBoundBase;
  return (o & 1) ? -p.ub(o >> 1) : p.lb(o >> 1);
}

// nᵀx - b at the current x (≥ 0 when the constraint holds).
template <int N, int ME, int MI>
double Solver<N, ME, MI>::slack(const ProblemType& p, int id) const noexcept {
  if (id < kBoundBase) {
    const double* a;
    double sign = 1.0;
    if (id < kRowBase) {
      a = p.Aeq.data() + id * N;
    } else {
      const int o = id - kRowBase;
      a = p.A.data() + (o >> 1) * N;
      if (o & 1) {
        sign = -1.0;
      }
    }
    return sign * detail::dot<N>(a, x_) - rhs(p, id);
  }
  const int o = id - kBoundBase;
  return ((o & 1) ? -x_[o >> 1] : x_[o >> 1]) - rhs(p, id);
}

template <int N, int ME, int MI>
void Solver<N, ME, MI>::mark(int id, bool active) noexcept {
  if (id < kRowBase) {
    return;
  }
  if (id < kBoundBase) {
    const int o = id - kRowBase;
    row_state_[o >> 1] = active ? static_cast<std::int8_t>(1 + (o & 1)) : 0;
  } else {
    const int o = id - kBoundBase;
    bound_state_[o >> 1] = active ? static_cast<std::int8_t>(1 + (o & 1)) : 0;
  }
}

// Givens rotations from the bottom that zero d[q+1..N-1], applied to the columns of J.
template <int N, int ME, int MI>
void Solver<N, ME, MI>::rotate_into_r(double* d, int q) noexcept {
  for (int j = N - 1; j > q; --j) {
    const double b = d[j];
    if (b == 0.0) {
      continue;
    }
    const double a = d[j - 1];
    const double h = std::sqrt(a * a + b * b);
    const double inv_h = 1.0 / h;
    const double c = a * inv_h, s = b * inv_h;
    d[j - 1] = h;
    detail::rotate<N>(j_[j - 1], j_[j], c, s);
  }
}

// Append constraint `id` (d = Jᵀn, independent of the active set) to the factorization: Givens
// rotations from the bottom zero d[q+1..N-1] and are applied to the columns of J; the rest of d
// becomes column q of R.
template <int N, int ME, int MI>
void Solver<N, ME, MI>::add_active(const double* d_in, int id, double u) noexcept {
  double d[N];
  for (int c = 0; c < N; ++c) {
    d[c] = d_in[c];
  }
  const int q = q_;
  // (N == 1 has nothing to rotate; the guard also keeps g++'s array-bounds analysis quiet.)
  if constexpr (N > 1) {
    rotate_into_r(d, q);
  }
  for (int k = 0; k <= q; ++k) {
    r_[q][k] = d[k];
  }
  r_inv_[q] = 1.0 / d[q];
  active_[q] = id;
  u_[q] = u;
  q_ = q + 1;
  mark(id, true);
}

// Enter the independent equalities (q_ = 0 before) with one Householder reflection each instead of
// up to N-1 Givens rotations. The instruction count is about the same, but a row needs one square
// root and one division instead of one of each per rotation, and those form the serial chain of
// the set-up (README, "Measured"). D = Jᵀ Aeqᵀ once, then for each column e the reflection that
// maps D[q.., e] onto e_q is applied to J's columns q.. and to the later columns of D (Jᵀ of the
// later rows with the updated J). Dependent rows are skipped (checked for consistency after x is
// known).
template <int N, int ME, int MI>
void Solver<N, ME, MI>::add_equalities(const ProblemType& p, double dep2) noexcept {
  constexpr int kE = ME > 0 ? ME : 1;
  double dcol[kE][N];
  const int n_eq = p.n_eq;
  if (n_eq > ME) {
    __builtin_unreachable();  // checked by valid(); tells g++'s array-bounds check too
  }
  for (int e = 0; e < n_eq; ++e) {
    normal_in_j(p, e, dcol[e]);
  }
  int q = 0;
  for (int e = 0; e < n_eq; ++e) {
    double* d = dcol[e];
    double dd = 0.0, dz = 0.0;
    for (int c = 0; c < q; ++c) {
      dd += d[c] * d[c];
    }
    for (int c = q; c < N; ++c) {
      dz += d[c] * d[c];
    }
    dd += dz;
    if (!(q < N && dz > dep2 * dd)) {
      skipped_eq_[n_skipped_eq_++] = e;
      continue;
    }
    double beta = d[q];
    if (q + 1 < N) {
      // H = I - v vᵀ / (β(β - α)) with v = d[q..] - β e_q maps d[q..] to β e_q. β has the sign
      // opposite to α = d[q], so β(β - α) = |d₂|² + |α||d₂| > 0 and v has no cancellation.
      const double alpha = d[q];
      const double norm = std::sqrt(dz);
      beta = alpha > 0.0 ? -norm : norm;
      const double scale = 1.0 / (beta * (beta - alpha));
      // v is zero above q, so every loop below can have the fixed length N (straight-line SIMD
      // code; the zeros leave J's columns 0..q-1 and D's rows 0..q-1 exactly as they are).
      alignas(16) double v[N];
#pragma GCC unroll 64
      for (int c = 0; c < N; ++c) {
        v[c] = c < q ? 0.0 : d[c];
      }
      v[q] = alpha - beta;
      const detail::ConstVecMap<N> vv(v);
      detail::Vec<N> w = detail::Vec<N>::Zero();
#pragma GCC unroll 64
      for (int c = 0; c < N; ++c) {
        w += v[c] * detail::ConstVecMap<N>(j_[c]);
      }
      w *= scale;
#pragma GCC unroll 64
      for (int c = 0; c < N; ++c) {
        detail::VecMap<N>{j_[c]} -= v[c] * w;
      }
      for (int e2 = e + 1; e2 < n_eq; ++e2) {
        detail::VecMap<N> d2(dcol[e2]);
        d2 -= (scale * vv.dot(d2)) * vv;
      }
    }
    for (int k = 0; k < q; ++k) {
      r_[q][k] = d[k];
    }
    r_[q][q] = beta;
    r_inv_[q] = 1.0 / beta;
    active_[q] = e;
    u_[q] = 0.0;
    ++q;
  }
  q_ = q;
}

// Remove the active constraint at `position` (never an equality): shift the later columns of R
// left and restore its triangular form with Givens rotations on neighbouring rows, applied to J
// too.
template <int N, int ME, int MI>
void Solver<N, ME, MI>::drop_active(int position) noexcept {
  mark(active_[position], false);
  const int q = q_;
  for (int j = position; j < q - 1; ++j) {
    active_[j] = active_[j + 1];
    u_[j] = u_[j + 1];
    for (int k = 0; k <= j + 1; ++k) {
      r_[j][k] = r_[j + 1][k];
    }
  }
  if constexpr (N > 1) {  // (N == 1: nothing to rotate; keeps g++'s array-bounds check quiet)
    for (int j = position; j < q - 1; ++j) {
      const double b = r_[j][j + 1];
      if (b == 0.0) {
        continue;
      }
      const double a = r_[j][j];
      const double h = std::sqrt(a * a + b * b);
      const double inv_h = 1.0 / h;
      const double c = a * inv_h, s = b * inv_h;
      r_[j][j] = h;
      r_[j][j + 1] = 0.0;
      for (int k = j + 1; k < q - 1; ++k) {
        const double t1 = r_[k][j], t2 = r_[k][j + 1];
        r_[k][j] = c * t1 + s * t2;
        r_[k][j + 1] = c * t2 - s * t1;
      }
      detail::rotate<N>(j_[j], j_[j + 1], c, s);
    }
  }
  for (int j = position; j < q - 1; ++j) {
    r_inv_[j] = 1.0 / r_[j][j];
  }
  q_ = q - 1;
}

// Minimizer over the active set taken as equalities, and its multipliers, from the factorization:
// v = Jᵀf, Rᵀw = b_A, x = J₁w − J₂v₂, u = R⁻¹(w + v₁).
template <int N, int ME, int MI>
void Solver<N, ME, MI>::primal_dual_from_factor(const ProblemType& p) noexcept {
  const int q = q_;
  if (q > N) {
    __builtin_unreachable();  // invariant q_ ≤ N; tells g++'s array-bounds check too
  }
  double v[N];
  for (int c = 0; c < N; ++c) {
    v[c] = detail::dot<N>(j_[c], p.f.data());
  }
  double w[N];
  for (int i = 0; i < q; ++i) {
    double t = rhs(p, active_[i]);
    for (int k = 0; k < i; ++k) {
      t -= r_[i][k] * w[k];
    }
    w[i] = t * r_inv_[i];
  }
  detail::Vec<N> x = detail::Vec<N>::Zero();
  for (int c = 0; c < N; ++c) {
    x += (c < q ? w[c] : -v[c]) * detail::ConstVecMap<N>(j_[c]);
  }
  detail::VecMap<N>{x_} = x;
  for (int i = q - 1; i >= 0; --i) {
    double t = w[i] + v[i];
    for (int k = i + 1; k < q; ++k) {
      t -= r_[k][i] * u_[k];
    }
    u_[i] = t * r_inv_[i];
  }
}

template <int N, int ME, int MI>
bool Solver<N, ME, MI>::primal_feasible(const ProblemType& p, double tol) const noexcept {
  for (int e = 0; e < p.n_eq; ++e) {
    if (std::abs(slack(p, e)) > tol * (1.0 + std::abs(p.beq(e)))) {
      return false;
    }
  }
  for (int id = kRowBase; id < kRowBase + 2 * p.n_in; ++id) {
    const double b = rhs(p, id);
    if (std::abs(b) == kInf) {
      continue;
    }
    if (slack(p, id) < -tol * (1.0 + std::abs(b))) {
      return false;
    }
  }
  for (int id = kBoundBase; id < kBoundBase + 2 * N; ++id) {
    const double b = rhs(p, id);
    if (std::abs(b) == kInf) {
      continue;
    }
    if (slack(p, id) < -tol * (1.0 + std::abs(b))) {
      return false;
    }
  }
  return true;
}

template <int N, int ME, int MI>
const typename Solver<N, ME, MI>::ResultType& Solver<N, ME, MI>::fail(Status status) noexcept {
  result_.status = status;
  result_.iterations = 0;
  result_.primal_feasible = false;
  result_.x.setZero();
  result_.y_eq.setZero();
  result_.y_in.setZero();
  result_.y_bound.setZero();
  result_.row_active.fill(ActiveSide::inactive);
  result_.bound_active.fill(ActiveSide::inactive);
  result_.n_active = 0;
  n_warm_ = 0;
  return result_;
}

template <int N, int ME, int MI>
const typename Solver<N, ME, MI>::ResultType& Solver<N, ME, MI>::finish(const ProblemType& p,
                                                                        Status status,
                                                                        int iterations,
                                                                        double tol) noexcept {
  ResultType& res = result_;
  res.status = status;
  res.iterations = iterations;
  for (int k = 0; k < N; ++k) {
    res.x(k) = x_[k];
  }
  res.y_eq.setZero();
  res.y_in.setZero();
  res.y_bound.setZero();
  for (int i = 0; i < p.n_in; ++i) {
    res.row_active[i] = static_cast<ActiveSide>(row_state_[i]);
  }
  for (int i = p.n_in; i < MI; ++i) {
    res.row_active[i] = ActiveSide::inactive;
  }
  for (int i = 0; i < N; ++i) {
    res.bound_active[i] = static_cast<ActiveSide>(bound_state_[i]);
  }
  int n_active = 0;
  n_warm_ = 0;
  for (int j = 0; j < q_; ++j) {
    const int id = active_[j];
    const double u = u_[j];
    if (id < kRowBase) {
      res.y_eq(id) = -u;
      continue;
    }
    ActiveConstraint& a = res.active[n_active++];
    if (id < kBoundBase) {
      const int o = id - kRowBase;
      res.y_in(o >> 1) = (o & 1) ? u : -u;
      a = {ConstraintKind::row, (o & 1) ? ActiveSide::upper : ActiveSide::lower,
           static_cast<std::int16_t>(o >> 1)};
    } else {
      const int o = id - kBoundBase;
      res.y_bound(o >> 1) = (o & 1) ? u : -u;
      a = {ConstraintKind::bound, (o & 1) ? ActiveSide::upper : ActiveSide::lower,
           static_cast<std::int16_t>(o >> 1)};
    }
    if (status != Status::infeasible) {
      warm_[n_warm_++] = id;
    }
  }
  res.n_active = n_active;
  res.primal_feasible = status == Status::optimal || primal_feasible(p, tol);
  return res;
}

template <int N, int ME, int MI>
const typename Solver<N, ME, MI>::ResultType& Solver<N, ME, MI>::solve(
    const ProblemType& p, const Settings& settings) noexcept {
  if (!valid(p) || !factor(p)) {
    return fail(Status::invalid_input);
  }
  const double tol = settings.primal_tolerance;
  const double dep2 = settings.dependence_tolerance * settings.dependence_tolerance;
  const int cap = settings.max_iterations;

  q_ = 0;
  n_skipped_eq_ = 0;
  for (int i = 0; i < MI; ++i) {
    row_state_[i] = 0;
  }
  for (int i = 0; i < N; ++i) {
    bound_state_[i] = 0;
  }

  // Set-up: equalities, then (warm start) the previous active inequalities, enter the factorization
  // as long as they are linearly independent. At most N adds, each O(N²).
  add_equalities(p, dep2);
  double d[N];
  q_eq_ = q_;
  if (settings.warm_start) {
    for (int w = 0; w < n_warm_ && q_ < N; ++w) {
      const int id = warm_[w];
      if (id < kBoundBase && ((id - kRowBase) >> 1) >= p.n_in) {
        continue;  // row no longer exists
      }
      if (std::abs(rhs(p, id)) == kInf) {
        continue;  // side no longer exists
      }
      normal_in_j(p, id, d);
      double dd = 0.0, dz = 0.0;
      for (int c = 0; c < N; ++c) {
        dd += d[c] * d[c];
        if (c >= q_) {
          dz += d[c] * d[c];
        }
      }
      if (dz > dep2 * dd) {
        add_active(d, id, 0.0);
      }
    }
  }
  primal_dual_from_factor(p);
  // A warm set may have wrong-signed multipliers: drop the most negative until the pair is dual
  // feasible (at most N drops), which makes it a valid start for the dual method.
  while (q_ > q_eq_) {
    int worst = -1;
    double most = 0.0;
    for (int j = q_eq_; j < q_; ++j) {
      if (u_[j] < most) {
        most = u_[j];
        worst = j;
      }
    }
    if (worst < 0) {
      break;
    }
    drop_active(worst);
    primal_dual_from_factor(p);
  }
  for (int k = 0; k < n_skipped_eq_; ++k) {
    const int e = skipped_eq_[k];
    if (std::abs(slack(p, e)) > tol * (1.0 + std::abs(p.beq(e)))) {
      return finish(p, Status::infeasible, 0, tol);
    }
  }

  int iterations = 0;
  double r[N] = {};
  for (;;) {
    // Most violated inactive constraint. Infinite sides give +inf slack and are never chosen.
    int p_id = -1;
    double sp = 0.0;
    for (int i = 0; i < p.n_in; ++i) {
      if (row_state_[i] != 0) {
        continue;
      }
      const double* a = p.A.data() + i * N;
      const double ax = detail::dot<N>(a, x_);
      const double lo = p.lower(i), up = p.upper(i);
      const double s_lo = ax - lo, s_up = up - ax;
      if (s_lo < sp && s_lo < -tol * (1.0 + std::abs(lo))) {
        sp = s_lo;
        p_id = kRowBase + 2 * i;
      }
      if (s_up < sp && s_up < -tol * (1.0 + std::abs(up))) {
        sp = s_up;
        p_id = kRowBase + 2 * i + 1;
      }
    }
    for (int i = 0; i < N; ++i) {
      if (bound_state_[i] != 0) {
        continue;
      }
      const double lo = p.lb(i), up = p.ub(i);
      const double s_lo = x_[i] - lo, s_up = up - x_[i];
      if (s_lo < sp && s_lo < -tol * (1.0 + std::abs(lo))) {
        sp = s_lo;
        p_id = kBoundBase + 2 * i;
      }
      if (s_up < sp && s_up < -tol * (1.0 + std::abs(up))) {
        sp = s_up;
        p_id = kBoundBase + 2 * i + 1;
      }
    }
    if (p_id < 0) {
      return finish(p, Status::optimal, iterations, tol);
    }

    // Move towards satisfying p: a dual step (multipliers) and, while p is independent of the
    // active set, a primal step; stop at the first blocking multiplier (drop it) or at p (add it).
    double up_p = 0.0;
    for (;;) {
      if (iterations >= cap) {
        return finish(p, Status::iteration_limit, iterations, tol);
      }
      normal_in_j(p, p_id, d);
      const int q = q_;
      double dd = 0.0, dz = 0.0;
      for (int c = 0; c < q; ++c) {
        dd += d[c] * d[c];
      }
      for (int c = q; c < N; ++c) {
        dz += d[c] * d[c];
      }
      dd += dz;
      for (int i = q - 1; i >= 0; --i) {
        double t = d[i];
        for (int k = i + 1; k < q; ++k) {
          t -= r_[k][i] * r[k];
        }
        r[i] = t * r_inv_[i];
      }
      double t1 = kInf;
      int block = -1;
      for (int j = q_eq_; j < q; ++j) {
        if (r[j] > 0.0) {
          const double ratio = u_[j] / r[j];
          if (ratio < t1) {
            t1 = ratio;
            block = j;
          }
        }
      }
      const bool independent = dz > dep2 * dd;
      if (!independent && block < 0) {
        return finish(p, Status::infeasible, iterations, tol);
      }
      const double t2 = independent ? -sp / dz : kInf;
      const double t = t2 <= t1 ? t2 : t1;
      if (independent) {
        detail::Vec<N> z = detail::Vec<N>::Zero();
        for (int c = q; c < N; ++c) {
          z += d[c] * detail::ConstVecMap<N>(j_[c]);
        }
        detail::VecMap<N>{x_} += t * z;
        sp += t * dz;
      }
      for (int j = 0; j < q_eq_; ++j) {
        u_[j] -= t * r[j];
      }
      // Rounding must not leave a (blocking) multiplier below zero: the next ratio would be < 0.
      for (int j = q_eq_; j < q; ++j) {
        const double u = u_[j] - t * r[j];
        u_[j] = u > 0.0 ? u : 0.0;
      }
      up_p += t;
      ++iterations;
      if (t2 <= t1) {
        add_active(d, p_id, up_p);
        break;
      }
      drop_active(block);
    }
  }
}

}  // namespace orbit::control::qp
