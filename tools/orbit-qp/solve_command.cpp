// `orbit-qp solve FILE`: solves every problem of the file and prints status, iterations and x.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <utility>

#include "commands.hpp"
#include "orbit/control/qp/solver.hpp"
#include "problem_text.hpp"

namespace orbit::tools::qp {
namespace {

namespace cq = control::qp;
constexpr int kMaxEq = 16;
constexpr int kMaxIn = 64;

const char* status_name(cq::Status s) {
  switch (s) {
    case cq::Status::optimal:
      return "optimal";
    case cq::Status::infeasible:
      return "infeasible";
    case cq::Status::iteration_limit:
      return "iteration_limit";
    case cq::Status::invalid_input:
      return "invalid_input";
  }
  return "?";
}

template <int N>
void solve_one(const TextProblem& t, const cq::Settings& settings, int index) {
  using S = cq::Solver<N, kMaxEq, kMaxIn>;
  // Heap use is fine in the tool; it keeps large objects off the stack.
  auto solver = std::make_unique<S>();
  auto p = std::make_unique<typename S::ProblemType>();
  p->n_eq = t.n_eq;
  p->n_in = t.n_in;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      p->H(i, j) = t.H[i * N + j];
    }
    p->f(i) = t.f[i];
    p->lb(i) = t.lb[i];
    p->ub(i) = t.ub[i];
  }
  for (int e = 0; e < t.n_eq; ++e) {
    for (int k = 0; k < N; ++k) {
      p->Aeq(e, k) = t.Aeq[e * N + k];
    }
    p->beq(e) = t.beq[e];
  }
  for (int r = 0; r < t.n_in; ++r) {
    for (int k = 0; k < N; ++k) {
      p->A(r, k) = t.A[r * N + k];
    }
    p->lower(r) = t.lower[r];
    p->upper(r) = t.upper[r];
  }
  const auto& r = solver->solve(*p, settings);
  std::printf("problem %d (line %d): %s, iterations %d", index, t.line, status_name(r.status),
              r.iterations);
  if (r.status == cq::Status::iteration_limit) {
    std::printf(", x %s", r.primal_feasible ? "primal feasible" : "not primal feasible");
  }
  std::printf("\nx");
  for (int i = 0; i < N; ++i) {
    std::printf(" %.17g", r.x(i));
  }
  std::printf("\n");
}

template <int... Ns>
bool dispatch(std::integer_sequence<int, Ns...>, const TextProblem& t, const cq::Settings& s,
              int index) {
  return ((t.n == Ns + 1 ? (solve_one<Ns + 1>(t, s, index), true) : false) || ...);
}

}  // namespace

int solve_command(int argc, char** argv) {
  cq::Settings settings;
  const char* file = nullptr;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--max-iterations") == 0 && i + 1 < argc) {
      settings.max_iterations = std::atoi(argv[++i]);
    } else if (file == nullptr) {
      file = argv[i];
    } else {
      std::cerr << "orbit-qp solve: unexpected argument '" << argv[i] << "'\n";
      return 2;
    }
  }
  if (file == nullptr) {
    std::cerr << "usage: orbit-qp solve [--max-iterations N] FILE\n";
    return 2;
  }
  std::ifstream in(file);
  if (!in) {
    std::cerr << "orbit-qp solve: cannot open " << file << "\n";
    return 1;
  }
  std::vector<TextProblem> problems;
  std::string error;
  if (!read_problems(in, problems, error)) {
    std::cerr << file << ":" << error << "\n";
    return 1;
  }
  int index = 0;
  for (const TextProblem& t : problems) {
    ++index;
    if (t.n_eq > kMaxEq || t.n_in > kMaxIn ||
        !dispatch(std::make_integer_sequence<int, 8>{}, t, settings, index)) {
      std::cerr << file << ":line " << t.line << ": sizes above the tool's capacity (n ≤ 8, "
                << kMaxEq << " equality rows, " << kMaxIn << " inequality rows)\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace orbit::tools::qp
