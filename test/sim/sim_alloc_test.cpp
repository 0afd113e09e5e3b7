// The simulator's run-time paths (step, device read/write, lockstep sleep) allocate nothing:
// they run inside the RT loop's lockstep tests, which count allocations (DESIGN section 3).
// This executable replaces the global operator new/delete to count calls while armed.
#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include <gtest/gtest.h>

#include "orbit/sim/lockstep_clock.hpp"
#include "orbit/sim/sim_arm.hpp"
#include "orbit/sim/sim_base.hpp"
#include "orbit/sim/sim_range_sensors.hpp"
#include "sim_test_model.hpp"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1);
  }
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* counted_aligned_alloc(std::size_t n, std::align_val_t al) {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1);
  }
  const auto a = static_cast<std::size_t>(al);
  void* p = std::aligned_alloc(a, (n + a - 1) / a * a);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_aligned_alloc(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_aligned_alloc(n, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace orbit::sim {
namespace {

TEST(SimAllocation, RunTimePathsDoNotAllocate) {
  SimConfig cfg;
  cfg.quantize_encoders = true;
  cfg.arm_position_noise_std = 1e-4;
  cfg.scanner.range_noise_std = 0.01;
  cfg.initial_q = test::forward_pose();
  auto sim = std::make_unique<Simulator>(test::youbot_model(), cfg);
  (void)sim->scene().set_cube({{0.9, 0.0, 0.25}, 0.1, 0.0});
  (void)sim->scene().add_cylinder({1.5, 1.0, 0.2, kInfiniteHeight});
  LockstepClock clock(*sim);
  auto arm = std::make_unique<SimArm>(*sim);
  auto base = std::make_unique<SimBase>(*sim);
  auto scanner = std::make_unique<SimBaseScanner>(*sim);
  auto wrist = std::make_unique<SimWristDepth>(*sim);
  auto reading = std::make_unique<hal::RangeReading>();
  hal::ArmFeedback af;
  hal::BaseFeedback bf;
  (void)arm->enable(true);
  (void)base->enable(true);
  int fresh_scans = 0;
  g_allocations = 0;
  g_armed = true;
  for (int cycle = 0; cycle < 500; ++cycle) {
    (void)arm->read(af);
    (void)base->read(bf);
    if (scanner->read(*reading) == hal::IoResult::ok) {
      ++fresh_scans;
    }
    (void)wrist->read(*reading);
    (void)arm->write_velocity({0.1, -0.1, 0.1, 0.1, 0.1});
    (void)base->write_twist(0.1, 0.0, 0.2);
    if (cycle == 100) {
      arm->drop_feedback(2);
    }
    clock.sleep_until_ns(clock.now_ns() + 4'000'000);
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(fresh_scans, 20);  // the loop really ran the sensors
  // The counter works (so the 0 above means something).
  g_armed = true;
  auto probe = std::make_unique<int>(1);
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 1);
}

}  // namespace
}  // namespace orbit::sim
