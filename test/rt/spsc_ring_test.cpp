// SpscRing: single-thread semantics and a two-thread stress test (DESIGN §1, §3).
#include "orbit/fw/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <thread>

#include "stress_config.hpp"

namespace {

using orbit::fw::SpscRing;
using orbit::test::kStressMessages;
using orbit::test::spin_pause;

// ---- single-thread semantics ----------------------------------------------------------------

TEST(SpscRing, StorageIsInsideTheObjectAndCacheLineAligned) {
  using Ring = SpscRing<std::array<std::uint64_t, 128>, 256>;
  static_assert(sizeof(Ring) >= std::size_t{256} * 1024, "the records are stored inline");
  static_assert(alignof(Ring) >= orbit::fw::kCacheLineBytes);
  EXPECT_EQ(Ring::capacity(), 256U);
}

TEST(SpscRing, EmptyRingPopsNothing) {
  SpscRing<int, 4> ring;
  int out = -7;
  EXPECT_FALSE(ring.try_pop(out));
  EXPECT_EQ(out, -7) << "a failed pop leaves its argument untouched";
  EXPECT_EQ(ring.size_approx(), 0U);
  EXPECT_TRUE(ring.empty_approx());
  EXPECT_EQ(ring.dropped(), 0U);
}

TEST(SpscRing, PopsInFifoOrder) {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(ring.try_push(100 + i));
    EXPECT_EQ(ring.size_approx(), static_cast<std::size_t>(i + 1));
  }
  for (int i = 0; i < 5; ++i) {
    int out = 0;
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, 100 + i);
  }
  int out = 0;
  EXPECT_FALSE(ring.try_pop(out));
}

TEST(SpscRing, FullRingDropsNewItemsAndCountsThem) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.try_push(i)) << "all Capacity slots are usable";
  }
  EXPECT_EQ(ring.size_approx(), 4U);
  EXPECT_FALSE(ring.try_push(40));
  EXPECT_FALSE(ring.try_push(41));
  EXPECT_FALSE(ring.try_push(42));
  EXPECT_EQ(ring.dropped(), 3U);
  EXPECT_EQ(ring.size_approx(), 4U);

  // The ring kept the oldest records; the refused ones are gone.
  int out = -1;
  ASSERT_TRUE(ring.try_pop(out));
  EXPECT_EQ(out, 0);
  ASSERT_TRUE(ring.try_push(50)) << "one free slot after one pop";
  EXPECT_FALSE(ring.try_push(51));
  EXPECT_EQ(ring.dropped(), 4U);
  for (int expected : {1, 2, 3, 50}) {
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(ring.try_pop(out));
}

TEST(SpscRing, WrapsAroundManyTimes) {
  // Batches of 1..8 pushes followed by the matching pops walk the indices around an 8-slot ring
  // ~1000 times at every possible offset.
  SpscRing<std::uint32_t, 8> ring;
  std::uint32_t next_push = 0;
  std::uint32_t next_pop = 0;
  for (int round = 0; round < 2000; ++round) {
    const int batch = 1 + round % 8;
    for (int i = 0; i < batch; ++i) {
      ASSERT_TRUE(ring.try_push(next_push++));
    }
    ASSERT_EQ(ring.size_approx(), static_cast<std::size_t>(batch));
    for (int i = 0; i < batch; ++i) {
      std::uint32_t out = 0;
      ASSERT_TRUE(ring.try_pop(out));
      ASSERT_EQ(out, next_pop++);
    }
  }
  EXPECT_GT(next_push, 8U * 1000U);
  EXPECT_EQ(ring.dropped(), 0U);
}

TEST(SpscRing, LargeRecordsCopyWhole) {
  using Record = std::array<std::uint64_t, 128>;  // a telemetry-sized (1 kB) record
  auto ring = std::make_unique<SpscRing<Record, 4>>();
  for (std::uint64_t r = 0; r < 10; ++r) {
    Record in{};
    for (std::size_t k = 0; k < in.size(); ++k) {
      in[k] = r * 1000 + k;
    }
    ASSERT_TRUE(ring->try_push(in));
    Record out{};
    ASSERT_TRUE(ring->try_pop(out));
    EXPECT_EQ(out, in);
  }
}

// ---- concurrent stress ----------------------------------------------------------------------

// splitmix64: a bijective mixer, so every payload word depends on the sequence number.
constexpr std::uint64_t mix(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

template <std::size_t kWords>
struct Message {
  std::uint64_t seq;
  std::array<std::uint64_t, kWords> payload;
  std::uint64_t checksum;  // of the payload words, computed independently of how they were made
};

template <std::size_t kWords>
std::uint64_t checksum_of(const std::array<std::uint64_t, kWords>& payload) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ULL;  // FNV-1a style over whole words
  for (const std::uint64_t w : payload) {
    h = (h ^ w) * 0x100000001B3ULL;
  }
  return h;
}

template <std::size_t kWords>
Message<kWords> make_message(std::uint64_t seq) noexcept {
  Message<kWords> m{};
  m.seq = seq;
  for (std::size_t k = 0; k < kWords; ++k) {
    m.payload[k] = mix(seq * kWords + k);
  }
  m.checksum = checksum_of(m.payload);
  return m;
}

// A record is intact if its checksum matches its payload and the payload belongs to its seq: a
// record stitched from two writes fails one of the two.
template <std::size_t kWords>
bool is_intact(const Message<kWords>& m) noexcept {
  if (checksum_of(m.payload) != m.checksum) {
    return false;
  }
  for (std::size_t k = 0; k < kWords; ++k) {
    if (m.payload[k] != mix(m.seq * kWords + k)) {
      return false;
    }
  }
  return true;
}

struct StressResult {
  std::uint64_t sent = 0;
  std::uint64_t accepted = 0;  // try_push returned true
  std::uint64_t refused = 0;   // try_push returned false
  std::uint64_t accepted_seq_sum = 0;
  std::uint64_t received = 0;
  std::uint64_t received_seq_sum = 0;
  std::uint64_t torn = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t not_consecutive = 0;  // seq != number of records received before it
  double seconds = 0.0;
};

// The producer runs on the calling thread, the consumer on a second thread.
//  * kPaced: the producer waits while the ring is full (a consumer that keeps up), so no record
//    may be dropped.
//  * kBursts: the producer pushes bursts of kBurst records flat out, never retrying, and yields
//    between bursts, as the RT thread records a little and then sleeps to its next period. The
//    yield lets the consumer run even on a machine with no idle core, so records are both
//    delivered and dropped.
enum class Pacing { kPaced, kBursts };
constexpr std::uint64_t kBurst = 64;

template <class Ring>
StressResult run_stress(Ring& ring, std::uint64_t messages, Pacing pacing) {
  using Msg = typename Ring::value_type;
  StressResult r;
  std::atomic<bool> producer_done{false};

  std::thread consumer([&] {
    bool have_last = false;
    std::uint64_t last = 0;
    Msg m{};
    auto take = [&] {
      if (!is_intact(m)) {
        ++r.torn;
      }
      if (have_last && m.seq <= last) {
        ++r.out_of_order;
      }
      if (m.seq != r.received) {
        ++r.not_consecutive;
      }
      have_last = true;
      last = m.seq;
      r.received_seq_sum += m.seq;
      ++r.received;
    };
    for (;;) {
      if (ring.try_pop(m)) {
        take();
      } else if (producer_done.load(std::memory_order_acquire)) {
        // Every push happened before the flag was set: one final drain empties the ring.
        while (ring.try_pop(m)) {
          take();
        }
        return;
      } else {
        spin_pause();  // empty: yield rather than spin, the machine may have no core to spare
      }
    }
  });

  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t seq = 0; seq < messages; ++seq) {
    const Msg m = make_message<std::tuple_size_v<decltype(Msg::payload)>>(seq);
    if (pacing == Pacing::kPaced) {
      while (ring.size_approx() == Ring::capacity()) {
        spin_pause();
      }
    } else if (seq % kBurst == 0) {
      spin_pause();
    }
    ++r.sent;
    if (ring.try_push(m)) {
      ++r.accepted;
      r.accepted_seq_sum += seq;
    } else {
      ++r.refused;
    }
  }
  producer_done.store(true, std::memory_order_release);
  consumer.join();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void report(const char* name, const StressResult& r, std::uint64_t dropped) {
  std::printf("[   rt     ] %s: %llu sent, %llu received, %llu dropped in %.3f s (%.3g msg/s)\n",
              name, static_cast<unsigned long long>(r.sent),
              static_cast<unsigned long long>(r.received), static_cast<unsigned long long>(dropped),
              r.seconds, static_cast<double>(r.sent) / r.seconds);
}

void expect_lossy_invariants(const StressResult& r, std::uint64_t dropped, std::uint64_t sent) {
  EXPECT_EQ(r.sent, sent);
  EXPECT_EQ(r.torn, 0U) << "a record was read while being written";
  EXPECT_EQ(r.out_of_order, 0U) << "sequence numbers must strictly increase";
  EXPECT_EQ(r.received + dropped, r.sent) << "every record is either delivered or counted";
  EXPECT_EQ(dropped, r.refused) << "dropped() counts exactly the refused pushes";
  EXPECT_EQ(r.received, r.accepted);
  EXPECT_EQ(r.received_seq_sum, r.accepted_seq_sum)
      << "the consumer received exactly the records the producer got accepted";
}

using SmallMessage = Message<6>;  // 64 bytes: one cache line
static_assert(sizeof(SmallMessage) == 64);

TEST(SpscRingStress, BurstyProducerLosesNothingSilently) {
  auto ring = std::make_unique<SpscRing<SmallMessage, 1024>>();
  const StressResult r = run_stress(*ring, kStressMessages, Pacing::kBursts);
  report("bursty producer, 64 B, capacity 1024", r, ring->dropped());
  expect_lossy_invariants(r, ring->dropped(), kStressMessages);
}

TEST(SpscRingStress, KeptUpConsumerReceivesEverythingInOrder) {
  auto ring = std::make_unique<SpscRing<SmallMessage, 1024>>();
  const StressResult r = run_stress(*ring, kStressMessages, Pacing::kPaced);
  report("paced producer, 64 B, capacity 1024", r, ring->dropped());
  EXPECT_EQ(ring->dropped(), 0U);
  EXPECT_EQ(r.refused, 0U);
  EXPECT_EQ(r.received, kStressMessages);
  EXPECT_EQ(r.not_consecutive, 0U) << "without drops the consumer sees 0, 1, 2, ... exactly";
  EXPECT_EQ(r.torn, 0U);
  EXPECT_EQ(r.out_of_order, 0U);
}

TEST(SpscRingStress, TelemetrySizedRecordsArriveWhole) {
  using Record = Message<126>;  // 1 kB, 16 cache lines: tearing would show between lines
  static_assert(sizeof(Record) == 1024);
  auto ring = std::make_unique<SpscRing<Record, 64>>();
  const std::uint64_t messages = kStressMessages / 10;
  const StressResult r = run_stress(*ring, messages, Pacing::kBursts);
  report("bursty producer, 1 kB, capacity 64", r, ring->dropped());
  expect_lossy_invariants(r, ring->dropped(), messages);
}

}  // namespace
