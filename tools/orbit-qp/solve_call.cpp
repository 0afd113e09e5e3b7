// Out of line on purpose: the callgrind toggle and the timer both need a real call boundary.
#include "solve_call.hpp"

namespace orbit::tools::qp {

[[gnu::noinline]] const BenchSolver::ResultType& solve_call(
    BenchSolver& solver, const BenchQp& problem, const control::qp::Settings& settings) noexcept {
  return solver.solve(problem, settings);
}

}  // namespace orbit::tools::qp
