// A constraint row: a scalar function f(q) of the robot's state, and its rate ḟ = gradient · u
// for the command u = (qd1..qd5, vx, vy, wz) (DESIGN §4). Task and safety rows are built from it.
#pragma once

#include "orbit/control/types.hpp"

namespace orbit::control {

using RowVector = Eigen::Matrix<double, 1, kDofs>;

struct RowValue {
  double value = 0.0;                      // f(q)
  RowVector gradient = RowVector::Zero();  // ∂f/∂q mapped to u: ḟ = gradient · u
};

// The rate that drives f to its goal b exponentially with time constant 1/gain, plus the goal's
// own rate (the paper's feedback form, Problem 4.2): ḟ_target = ḃ − gain (f − b).
constexpr double feedback_rate(double value, double goal, double gain,
                               double goal_rate = 0.0) noexcept {
  return goal_rate - gain * (value - goal);
}

}  // namespace orbit::control
