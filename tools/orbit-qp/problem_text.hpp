// The plain-text problem format of `orbit-qp solve` (documented in control/qp/README.md).
#pragma once

#include <istream>
#include <string>
#include <vector>

namespace orbit::tools::qp {

// One problem as read from text, any size (the solve command checks it against its capacities).
struct TextProblem {
  int n = 0, n_eq = 0, n_in = 0;
  std::vector<double> H, f;      // n*n row-major, n
  std::vector<double> Aeq, beq;  // n_eq*n row-major, n_eq
  std::vector<double> A, lower, upper;
  std::vector<double> lb, ub;
  int line = 0;  // line of the "problem" header
};

// Reads every problem of `in`. On a format error returns false with "line L: what" in `error`.
bool read_problems(std::istream& in, std::vector<TextProblem>& out, std::string& error);

}  // namespace orbit::tools::qp
