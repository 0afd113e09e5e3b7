// Sizes of the concurrent stress tests. A build may define ORBIT_RT_STRESS_MESSAGES to change it
// (test/rt/CMakeLists.txt sets it for the ThreadSanitizer build, test_rt_tsan).
#pragma once

#include <cstdint>
#include <thread>

#ifndef ORBIT_RT_STRESS_MESSAGES
#define ORBIT_RT_STRESS_MESSAGES 10000000
#endif

namespace orbit::test {

inline constexpr std::uint64_t kStressMessages = ORBIT_RT_STRESS_MESSAGES;

// What a spinning side does when it has nothing to do. The machine running the tests may have
// fewer free cores than threads; yielding lets the other side run instead of burning the slice.
inline void spin_pause() noexcept {
  std::this_thread::yield();
}

}  // namespace orbit::test
