// No heap on the RT path (DESIGN §3): SpscRing push/pop and Mailbox publish/read allocate nothing.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>

#include "orbit/fw/mailbox.hpp"
#include "orbit/fw/spsc_ring.hpp"
#include "orbit/test/allocation_counter.hpp"

namespace {

using Record = std::array<std::uint64_t, 128>;

TEST(SpscRingAllocation, PushAndPopAllocateNothing) {
  auto ring = std::make_unique<orbit::fw::SpscRing<Record, 8>>();  // init time: may allocate
  Record in{};
  Record out{};
  long allocations = -1;
  long deallocations = -1;
  {
    orbit::test::AllocationCounter counter;
    for (std::uint64_t i = 0; i < 100; ++i) {  // also full (drops) and empty (failed pops)
      in[0] = i;
      ring->try_push(in);
      if (i % 3 == 0) {
        ring->try_pop(out);
      }
    }
    while (ring->try_pop(out)) {
    }
    ring->try_pop(out);
    allocations = counter.allocations();
    deallocations = counter.deallocations();
  }
  EXPECT_GT(ring->dropped(), 0U) << "the full path was exercised";
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(deallocations, 0);
}

TEST(MailboxAllocation, PublishAndReadAllocateNothing) {
  auto box = std::make_unique<orbit::fw::Mailbox<Record>>();
  Record in{};
  Record out{};
  long allocations = -1;
  long deallocations = -1;
  {
    orbit::test::AllocationCounter counter;
    box->read(out);  // the never-published path
    for (std::uint64_t i = 0; i < 100; ++i) {
      in[0] = i;
      box->publish(in);
      if (i % 2 == 0) {
        box->read(out);
      }
    }
    allocations = counter.allocations();
    deallocations = counter.deallocations();
  }
  EXPECT_EQ(box->version(), 99U);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(deallocations, 0);
}

TEST(SpscRingAllocation, CounterSeesAnAllocation) {
  // Guards the two tests above against a counter that counts nothing. A direct call of
  // ::operator new, because the compiler may elide a new-expression paired with its delete.
  ASSERT_STRNE(orbit::test::allocation_counting_mechanism(), "none");
  long allocations = -1;
  long deallocations = -1;
  {
    orbit::test::AllocationCounter counter;
    void* p = ::operator new(sizeof(Record));
    ::operator delete(p);
    allocations = counter.allocations();
    deallocations = counter.deallocations();
  }
  EXPECT_EQ(allocations, 1);
  EXPECT_EQ(deallocations, 1);
}

}  // namespace
