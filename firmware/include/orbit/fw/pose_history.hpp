// The wrist camera's world pose over the last cycles, so that a depth frame is placed in the world
// with the pose the camera had when the frame was taken, not when it arrived: a camera frame
// reaches the cycle 30-70 ms late (exposure, USB, orbit-depthd), and while orbiting at 0.1 m/s
// that is up to 7 mm of pivot error. RT-safe: fixed ring, bounded search.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Geometry>

namespace orbit::fw {

class PoseHistory {
 public:
  static constexpr std::size_t kCapacity = 64;  // 256 ms at 250 Hz

  void clear() noexcept { size_ = 0; }

  void push(std::int64_t t_ns, const Eigen::Isometry3d& T_w_e) noexcept {
    next_ = (next_ + 1) % kCapacity;
    entries_[next_] = {t_ns, T_w_e};
    size_ = size_ < kCapacity ? size_ + 1 : kCapacity;
  }

  // The pose of the newest entry at or before t_ns; the oldest one held if t_ns is older than all
  // of them; false only when the history is empty.
  bool at(std::int64_t t_ns, Eigen::Isometry3d& out) const noexcept {
    if (size_ == 0) {
      return false;
    }
    std::size_t i = next_;
    for (std::size_t k = 0; k < size_; ++k) {
      const Entry& e = entries_[i];
      out = e.T_w_e;
      if (e.t_ns <= t_ns) {
        return true;
      }
      i = (i + kCapacity - 1) % kCapacity;
    }
    return true;
  }

 private:
  struct Entry {
    std::int64_t t_ns = 0;
    Eigen::Isometry3d T_w_e = Eigen::Isometry3d::Identity();
  };
  std::array<Entry, kCapacity> entries_{};
  std::size_t next_ = kCapacity - 1;
  std::size_t size_ = 0;
};

}  // namespace orbit::fw
