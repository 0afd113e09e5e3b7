// The allocation counter must see every kind of heap call, only on its own thread, only while
// alive.
#include "orbit/test/allocation_counter.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

namespace {

// Keeps the compiler from eliding an allocation whose result is unused.
template <typename T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocationCounter, MechanismIsInstalled) {
  EXPECT_STRNE(orbit::test::allocation_counting_mechanism(), "none");
}

TEST(AllocationCounter, ZeroWhenNothingAllocates) {
  orbit::test::AllocationCounter counter;
  volatile double s = 0.0;
  for (int i = 0; i < 100; ++i) {
    s = s + i;
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(counter.deallocations(), 0);
}

TEST(AllocationCounter, CountsMallocFamily) {
  orbit::test::AllocationCounter counter;
  void* a = std::malloc(32);
  escape(a);
  void* b = std::calloc(4, 8);
  escape(b);
  a = std::realloc(a, 4096);
  escape(a);
  void* c = std::aligned_alloc(64, 128);
  escape(c);
  std::free(a);
  std::free(b);
  std::free(c);
  // realloc of a block counts as one allocation and one deallocation.
  EXPECT_EQ(counter.allocations(), 4);
  EXPECT_EQ(counter.deallocations(), 4);
}

TEST(AllocationCounter, CountsEveryOperatorNew) {
  orbit::test::AllocationCounter counter;
  int* a = new int(1);
  escape(a);
  int* b = new int[8];
  escape(b);
  int* c = new (std::nothrow) int(2);
  escape(c);
  struct alignas(64) Wide {
    double v[8];
  };
  Wide* d = new Wide;
  escape(d);
  Wide* e = new Wide[2];
  escape(e);
  delete a;
  delete[] b;
  delete c;
  delete d;
  delete[] e;
  std::vector<double> v(100);
  escape(v.data());
  EXPECT_EQ(counter.allocations(), 6);
  std::vector<double>().swap(v);  // releases the buffer (v = {} would keep it)
  EXPECT_EQ(counter.deallocations(), 6);
}

TEST(AllocationCounter, OnlyWhileAliveAndOnlyThisThread) {
  const long before = orbit::test::allocation_count();
  void* outside = std::malloc(16);
  escape(outside);
  std::free(outside);
  EXPECT_EQ(orbit::test::allocation_count(), before);

  orbit::test::AllocationCounter counter;
  std::thread other([] {
    for (int i = 0; i < 10; ++i) {
      void* p = std::malloc(64);
      escape(p);
      std::free(p);
    }
  });
  // Creating and joining the thread may allocate on this thread; measure around it only.
  other.join();
  const long after_join = counter.allocations();
  {
    orbit::test::AllocationCounter nested;
    void* p = std::malloc(8);
    escape(p);
    std::free(p);
    EXPECT_EQ(nested.allocations(), 1);
  }
  EXPECT_EQ(counter.allocations(), after_join + 1);
  EXPECT_LT(after_join, 10);  // the other thread's ten mallocs are not ours
}

}  // namespace
