// Data types of the dense QP: problem, settings and result. Capacities are template parameters so
// that every array lives inside the object (no heap); runtime row counts say how much is in use.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>

namespace orbit::control::qp {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

namespace detail {
// Rows of constraint matrices are read as contiguous arrays, so store them row-major. Eigen forbids
// RowMajor for column vectors, which is what a one-column matrix is.
template <int Rows, int Cols>
using RowMajorMatrix =
    Eigen::Matrix<double, Rows, Cols, (Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;
}  // namespace detail

// min ½ xᵀHx + fᵀx  s.t.  Aeq x = beq,  lower ≤ A x ≤ upper,  lb ≤ x ≤ ub.
// N variables; up to ME equality rows and MI double-sided inequality rows. Only the first n_eq rows
// of Aeq/beq and the first n_in rows of A/lower/upper are read. Either side of a row or bound may
// be infinite (±kInf). H must be symmetric positive definite; only its lower triangle is read.
template <int N, int ME, int MI>
struct Problem {
  static_assert(N >= 1 && N <= 64, "N variables: 1..64");
  static_assert(ME >= 0 && MI >= 0 && ME + 2 * MI + 2 * N < 32767, "row capacities");
  static constexpr int kVariables = N;
  static constexpr int kMaxEqualities = ME;
  static constexpr int kMaxInequalities = MI;

  Eigen::Matrix<double, N, N> H = Eigen::Matrix<double, N, N>::Identity();
  Eigen::Matrix<double, N, 1> f = Eigen::Matrix<double, N, 1>::Zero();
  detail::RowMajorMatrix<ME, N> Aeq = detail::RowMajorMatrix<ME, N>::Zero();
  Eigen::Matrix<double, ME, 1> beq = Eigen::Matrix<double, ME, 1>::Zero();
  detail::RowMajorMatrix<MI, N> A = detail::RowMajorMatrix<MI, N>::Zero();
  Eigen::Matrix<double, MI, 1> lower = Eigen::Matrix<double, MI, 1>::Constant(-kInf);
  Eigen::Matrix<double, MI, 1> upper = Eigen::Matrix<double, MI, 1>::Constant(kInf);
  Eigen::Matrix<double, N, 1> lb = Eigen::Matrix<double, N, 1>::Constant(-kInf);
  Eigen::Matrix<double, N, 1> ub = Eigen::Matrix<double, N, 1>::Constant(kInf);
  int n_eq = 0;  // equality rows in use, 0..ME
  int n_in = 0;  // inequality rows in use, 0..MI
};

struct Settings {
  // Hard cap on active-set changes (one add or one drop of an inequality row side or bound side
  // each). The work of one change is bounded (README), so the cap bounds the solve time.
  int max_iterations = 100;
  // Start from the active set of this solver object's previous solve (rows and bounds by index).
  bool warm_start = false;
  // A row/bound side b is violated when its slack is below -primal_tolerance * (1 + |b|).
  double primal_tolerance = 1e-11;
  // A constraint normal is linearly dependent on the active ones when the part of L⁻¹n outside the
  // span of the active set is below dependence_tolerance * |L⁻¹n| (H = L Lᵀ).
  double dependence_tolerance = 1e-10;
};

enum class Status : std::uint8_t {
  optimal,          // x is the minimizer; all constraints hold within the tolerance
  infeasible,       // a certificate was found: the constraints cannot all hold
  iteration_limit,  // the cap was reached; see Result::primal_feasible
  invalid_input,    // NaN/Inf data, lower > upper, H not positive definite, row counts out of range
};

enum class ActiveSide : std::int8_t { inactive = 0, lower = 1, upper = 2 };
enum class ConstraintKind : std::uint8_t { row = 0, bound = 1 };

// One active inequality: row `index` of A, or bound on variable `index`, at its lower/upper side.
struct ActiveConstraint {
  ConstraintKind kind = ConstraintKind::row;
  ActiveSide side = ActiveSide::inactive;
  std::int16_t index = 0;
};

// Multipliers satisfy H x + f + Aeqᵀ y_eq + Aᵀ y_in + y_bound = 0, with y ≥ 0 at an active upper
// side, y ≤ 0 at an active lower side and y = 0 for inactive rows and bounds.
template <int N, int ME, int MI>
struct Result {
  Status status = Status::invalid_input;
  int iterations = 0;            // active-set changes made by the dual loop (≤ max_iterations)
  bool primal_feasible = false;  // x satisfies every constraint within the tolerance
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, ME, 1> y_eq = Eigen::Matrix<double, ME, 1>::Zero();
  Eigen::Matrix<double, MI, 1> y_in = Eigen::Matrix<double, MI, 1>::Zero();
  Eigen::Matrix<double, N, 1> y_bound = Eigen::Matrix<double, N, 1>::Zero();
  std::array<ActiveSide, MI> row_active{};
  std::array<ActiveSide, N> bound_active{};
  std::array<ActiveConstraint, N> active{};  // the active inequalities, at most N (independent)
  int n_active = 0;
};

}  // namespace orbit::control::qp
