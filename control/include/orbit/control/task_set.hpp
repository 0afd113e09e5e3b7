// The soft task rows of one cycle: A u ≈ target, each with a weight, put into the QP objective as
// weighted least squares (so the QP stays feasible when the operator asks for the impossible).
#pragma once

#include "orbit/control/row.hpp"

namespace orbit::control {

inline constexpr int kMaxTaskRows = 8;

struct TaskSet {
  Eigen::Matrix<double, kMaxTaskRows, kDofs> A = Eigen::Matrix<double, kMaxTaskRows, kDofs>::Zero();
  Eigen::Matrix<double, kMaxTaskRows, 1> target = Eigen::Matrix<double, kMaxTaskRows, 1>::Zero();
  Eigen::Matrix<double, kMaxTaskRows, 1> weight = Eigen::Matrix<double, kMaxTaskRows, 1>::Zero();
  int count = 0;

  void clear() noexcept { count = 0; }
  // Adds one row; rows beyond kMaxTaskRows are a programming error and are dropped.
  void add(const RowVector& a, double row_target, double row_weight) noexcept {
    if (count < kMaxTaskRows) {
      A.row(count) = a;
      target(count) = row_target;
      weight(count) = row_weight;
      ++count;
    }
  }
};

}  // namespace orbit::control
