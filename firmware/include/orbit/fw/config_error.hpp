// The one error type of start-up: configuration, robot description and scenario files.
// Thrown only during init, never on the real-time path (DESIGN §6). what() reads
// "file:line: key: what is wrong" so an operator can fix the file without reading code.
#pragma once

#include <stdexcept>
#include <string>

namespace orbit::fw {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace orbit::fw
