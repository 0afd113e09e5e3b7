// A small, seedable, allocation-free random source for the simulator's noise.
// Our own generator (not std::normal_distribution) so a seed gives the same numbers with every
// standard library: noise is part of a test's input and must be reproducible bit for bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace orbit::sim {

// splitmix64: expands one 64-bit seed into well-mixed state words (Vigna's recommendation for
// seeding xoshiro). Also used to derive independent per-device streams from one config seed.
constexpr std::uint64_t splitmix64(std::uint64_t& x) noexcept {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// xoshiro256** with a Box-Muller Gaussian. Each sensor owns one, so reading one device never
// changes the noise another device sees.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) noexcept { reseed(seed); }

  void reseed(std::uint64_t seed) noexcept {
    for (auto& w : s_) {
      w = splitmix64(seed);
    }
    has_spare_ = false;
  }

  std::uint64_t next_u64() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in (0, 1]: never 0, so log() in Box-Muller is finite.
  double uniform01() noexcept { return (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53; }

  // Standard normal N(0, 1). Box-Muller yields pairs; the second is kept for the next call.
  double gaussian() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform01()));
    const double phi = 2.0 * std::numbers::pi * uniform01();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Seed of device stream `device` derived from the configured seed.
constexpr std::uint64_t device_seed(std::uint64_t seed, std::uint64_t device) noexcept {
  std::uint64_t x = seed ^ (0xD1B54A32D192ED03ull * (device + 1));
  return splitmix64(x);
}

}  // namespace orbit::sim
