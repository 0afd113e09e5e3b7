// SpscRing: the fixed-capacity, lock-free single-producer/single-consumer queue through which the
// RT thread hands telemetry records to the non-RT telemetry thread (DESIGN §1, step 6 "record").
//
// The RT thread must never wait for the telemetry thread, so a full ring drops the new record and
// counts the drop instead of blocking; the telemetry thread reports dropped() so a loss is visible.
// Storage lives inside the object (no heap, DESIGN §3): create the ring at init time, e.g. as a
// member of a long-lived object or with std::make_unique, never on the RT thread's stack.
//
// Memory-ordering argument. head_ and tail_ are monotonically increasing 64-bit counters (they
// cannot wrap in practice: 2^64 records at 1 MHz take 584 000 years); slot = counter &
// (Capacity-1). Invariant: 0 <= head_ - tail_ <= Capacity. Only the producer writes head_, only the
// consumer tail_.
//  * Producer: writes slots_[head & mask], then head_.store(head + 1, release).
//    Consumer: head_.load(acquire) sees head + 1, then reads that slot.
//    The release/acquire pair makes the slot write happen-before the slot read: the consumer never
//    sees a partially written record.
//  * Consumer: reads slots_[tail & mask], then tail_.store(tail + 1, release).
//    Producer: tail_.load(acquire) sees tail + 1 before it reuses that slot.
//    This pair makes the consumer's read of a slot happen-before the producer's next write to it:
//    the producer never overwrites a record that is still being copied out.
//  * Each side reads its own counter with relaxed ordering (it is the only writer), and keeps a
//    cached copy of the other side's counter, refreshed only when the cached value says "full" or
//    "empty"; this keeps the other side's cache line from bouncing on every call.
//  * dropped_ is a statistic written only by the producer; relaxed ordering suffices because no
//    other memory is published through it.
// No seq_cst operation and no read-modify-write is needed: every location has a single writer.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace orbit::fw {

// Cache-line size of the target CPUs (x86-64, ARMv8). Fixed rather than
// std::hardware_destructive_interference_size, whose value may differ between compilers (ABI).
inline constexpr std::size_t kCacheLineBytes = 64;

template <typename T, std::size_t Capacity>
class SpscRing {
  // T owns nothing (no heap, no handles): copying it on the RT path is a plain member-wise copy
  // that cannot allocate. Trivial destructibility is the check, since Eigen's fixed-size types
  // are trivially destructible but not trivially copyable (their copy operators are
  // user-provided, and do no more than copy the coefficients).
  static_assert(std::is_trivially_destructible_v<T> && std::is_copy_assignable_v<T>,
                "SpscRing copies records on the RT path: T must own nothing (trivially "
                "destructible) and be copy-assignable");
  static_assert(std::is_default_constructible_v<T>, "SpscRing stores T in a fixed array");
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0,
                "SpscRing capacity must be a power of two (index = counter & (Capacity - 1))");

 public:
  using value_type = T;
  static constexpr std::size_t capacity() noexcept { return Capacity; }

  SpscRing() noexcept = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer thread only. Copies item into the ring; if the ring is full, drops item, counts it in
  // dropped() and returns false. Never blocks; O(1); one copy of T.
  bool try_push(const T& item) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ == Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);  // pairs with the consumer's release
      if (head - tail_cache_ == Capacity) {
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & kMask] = item;
    head_.store(head + 1, std::memory_order_release);  // publishes the slot to the consumer
    return true;
  }

  // Consumer thread only. Moves the oldest record into out and returns true; returns false (out
  // untouched) if the ring is empty. Never blocks; O(1); one copy of T.
  bool try_pop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);  // pairs with the producer's release
      if (tail == head_cache_) {
        return false;
      }
    }
    out = slots_[tail & kMask];
    tail_.store(tail + 1, std::memory_order_release);  // hands the slot back to the producer
    return true;
  }

  // Any thread. Number of records in the ring at some instant during the call, in [0, Capacity].
  // Exact when called by the producer or consumer while the other side is idle.
  std::size_t size_approx() const noexcept {
    // tail first: both counters only grow, so a later head is >= the earlier tail.
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    const std::uint64_t size = head - tail;
    return size > Capacity ? Capacity : static_cast<std::size_t>(size);
  }

  bool empty_approx() const noexcept { return size_approx() == 0; }

  // Any thread. Records refused by try_push because the ring was full, since construction.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint64_t kMask = Capacity - 1;

  // Producer's cache line: written by the producer, read by the consumer only when it runs empty.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> head_{0};
  std::uint64_t tail_cache_ = 0;  // producer-private copy of tail_
  std::atomic<std::uint64_t> dropped_{0};

  // Consumer's cache line.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t head_cache_ = 0;  // consumer-private copy of head_

  // Records start on their own cache line, so the first slot does not share one with tail_.
  alignas(kCacheLineBytes) std::array<T, Capacity> slots_{};
};

}  // namespace orbit::fw
