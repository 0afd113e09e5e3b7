// Operator-facing text for what limited the motion ("joint 3 limit", "obstacle 0.46 m") and for
// the QP status: the log, the console and the status channel all say it the same way.
#pragma once

#include <cstddef>

#include "orbit/control/whole_body_controller.hpp"

namespace orbit::fw {

// Writes a short description of `a` into buf (always terminated); returns the length written.
// Allocation-free (snprintf into the caller's buffer).
std::size_t describe(const control::ActiveSafety& a, char* buf, std::size_t size) noexcept;

const char* to_string(control::qp::Status status) noexcept;

}  // namespace orbit::fw
