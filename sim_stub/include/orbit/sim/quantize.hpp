// Encoder quantization: the reported angle is a whole number of ticks. The tick grid is anchored
// at angle 0 (the URDF zero, which for the youBot arm is the calibration end stop of each joint,
// and an arbitrary start for the wheels).
#pragma once

#include <cmath>

namespace orbit::sim {

inline double quantize(double x, double resolution) noexcept {
  return std::round(x / resolution) * resolution;
}

}  // namespace orbit::sim
