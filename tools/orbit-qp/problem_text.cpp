// Tokenizer and reader for the `orbit-qp solve` text format: whitespace-separated tokens, '#'
// comments to the end of the line, numbers as strtod reads them (inf, -inf and nan included).
#include "problem_text.hpp"

#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace orbit::tools::qp {
namespace {

class Tokens {
 public:
  explicit Tokens(std::istream& in) : in_(in) {}

  bool next(std::string& tok) {
    for (;;) {
      if (line_stream_ >> tok) {
        return true;
      }
      std::string text;
      if (!std::getline(in_, text)) {
        return false;
      }
      ++line_;
      const auto hash = text.find('#');
      if (hash != std::string::npos) {
        text.erase(hash);
      }
      line_stream_.clear();
      line_stream_.str(text);
    }
  }
  int line() const { return line_; }

 private:
  std::istream& in_;
  std::istringstream line_stream_;
  int line_ = 0;
};

bool parse_number(const std::string& tok, double& v) {
  errno = 0;
  char* end = nullptr;
  v = std::strtod(tok.c_str(), &end);
  return end != tok.c_str() && *end == '\0';
}

bool parse_count(const std::string& tok, int& v) {
  char* end = nullptr;
  const long value = std::strtol(tok.c_str(), &end, 10);
  if (end == tok.c_str() || *end != '\0' || value < 0 || value > 100000) {
    return false;
  }
  v = static_cast<int>(value);
  return true;
}

}  // namespace

bool read_problems(std::istream& in, std::vector<TextProblem>& out, std::string& error) {
  Tokens tokens(in);
  std::string tok;
  const auto fail = [&](const std::string& what) {
    error = "line " + std::to_string(tokens.line()) + ": " + what;
    return false;
  };
  while (tokens.next(tok)) {
    if (tok != "problem") {
      return fail("expected 'problem', got '" + tok + "'");
    }
    TextProblem p;
    p.line = tokens.line();
    std::string a, b, c;
    if (!tokens.next(a) || !tokens.next(b) || !tokens.next(c) || !parse_count(a, p.n) ||
        !parse_count(b, p.n_eq) || !parse_count(c, p.n_in) || p.n == 0) {
      return fail("'problem' needs three counts: n (≥ 1), equality rows, inequality rows");
    }
    const auto numbers = [&](std::vector<double>& v, int count, const char* what) {
      for (int k = 0; k < count; ++k) {
        double value;
        if (!tokens.next(tok)) {
          return fail(std::string("end of file while reading ") + what);
        }
        if (!parse_number(tok, value)) {
          return fail(std::string("'") + tok + "' is not a number (in " + what + ")");
        }
        v.push_back(value);
      }
      return true;
    };
    if (!numbers(p.H, p.n * p.n, "H") || !numbers(p.f, p.n, "f")) {
      return false;
    }
    for (int e = 0; e < p.n_eq; ++e) {
      if (!numbers(p.Aeq, p.n, "an equality row") || !numbers(p.beq, 1, "beq")) {
        return false;
      }
    }
    for (int r = 0; r < p.n_in; ++r) {
      if (!numbers(p.lower, 1, "a row's lower side") ||
          !numbers(p.upper, 1, "a row's upper side") || !numbers(p.A, p.n, "an inequality row")) {
        return false;
      }
    }
    if (!numbers(p.lb, p.n, "lb") || !numbers(p.ub, p.n, "ub")) {
      return false;
    }
    out.push_back(std::move(p));
  }
  return true;
}

}  // namespace orbit::tools::qp
