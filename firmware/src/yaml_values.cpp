#include "orbit/fw/yaml_values.hpp"

#include <charconv>
#include <set>

namespace orbit::fw::yaml_values {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

bool contains(const Range& r, double v) {
  const bool lo_ok = r.lo_open ? v > r.lo : v >= r.lo;
  const bool hi_ok = r.hi_open ? v < r.hi : v <= r.hi;
  return lo_ok && hi_ok;
}

std::string fmt(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string describe(const Range& r) {
  if (r.lo == -kInf && r.hi == kInf) {
    return "any number";
  }
  if (r.hi == kInf) {
    return std::string(r.lo_open ? "> " : ">= ") + fmt(r.lo);
  }
  if (r.lo == -kInf) {
    return std::string(r.hi_open ? "< " : "<= ") + fmt(r.hi);
  }
  return std::string("in ") + (r.lo_open ? "(" : "[") + fmt(r.lo) + ", " + fmt(r.hi) +
         (r.hi_open ? ")" : "]");
}

std::string kind_of(const YAML::Node& n) {
  if (n.IsMap()) {
    return "a mapping";
  }
  if (n.IsSequence()) {
    return "a sequence";
  }
  if (n.IsNull()) {
    return "no value";
  }
  if (n.Tag() == "!") {
    return "the quoted string \"" + n.Scalar() + "\"";
  }
  return "'" + n.Scalar() + "'";
}

bool plain_scalar(const YAML::Node& n) {
  return n.IsScalar() && n.Tag() != "!";
}

bool yaml_non_finite(std::string_view s) {
  static const std::set<std::string_view> kSpellings = {
      ".inf",  ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", "-.inf", "-.Inf",
      "-.INF", ".nan", ".NaN", ".NAN",  "inf",   "-inf",  "nan",   "+inf"};
  return kSpellings.count(s) != 0;
}

}  // namespace orbit::fw::yaml_values
