// One solve call behind a function boundary that is never inlined, so that
//   valgrind --tool=callgrind --toggle-collect='*solve_call*' ...
// counts instructions inside the solve calls only (control/qp/README.md).
#pragma once

#include "orbit/control/qp/bench_problem.hpp"
#include "orbit/control/qp/solver.hpp"

namespace orbit::tools::qp {

using control::qp::bench::BenchQp;
using BenchSolver = control::qp::Solver<control::qp::bench::kN, control::qp::bench::kMaxEq,
                                        control::qp::bench::kMaxIn>;

const BenchSolver::ResultType& solve_call(BenchSolver& solver, const BenchQp& problem,
                                          const control::qp::Settings& settings) noexcept;

}  // namespace orbit::tools::qp
