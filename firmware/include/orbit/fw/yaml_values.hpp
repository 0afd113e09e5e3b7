// What the two validating YAML loaders (orbitd.yaml: config.cpp; scenarios: scenario.cpp) share:
// numeric ranges with open or closed ends and their wording in messages, and how a YAML node is
// named in "expected …, got …". Init-time only.
#pragma once

#include <yaml-cpp/yaml.h>

#include <limits>
#include <string>
#include <string_view>

namespace orbit::fw::yaml_values {

// An interval with open or closed ends; ±inf for "no bound".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
};
constexpr Range positive(double hi = std::numeric_limits<double>::infinity()) {
  return {0.0, hi, true, false};
}
constexpr Range non_negative(double hi = std::numeric_limits<double>::infinity()) {
  return {0.0, hi, false, false};
}
constexpr Range closed(double lo, double hi) {
  return {lo, hi, false, false};
}

bool contains(const Range& r, double v);
// "in (0, 0.1]", "> 0", "any number": the wording of every range message.
std::string describe(const Range& r);
// Shortest round-trip text of v ("0.004", "1e-06").
std::string fmt(double v);

// "a mapping", "a sequence", "no value", "the quoted string \"x\"", "'x'".
std::string kind_of(const YAML::Node& n);
// A scalar that was not quoted: only those may be numbers or booleans.
bool plain_scalar(const YAML::Node& n);
// YAML 1.2 core-schema spellings of non-finite floats (.inf, .nan, …), which from_chars does not
// know: the loaders refuse them by name.
bool yaml_non_finite(std::string_view s);

}  // namespace orbit::fw::yaml_values
