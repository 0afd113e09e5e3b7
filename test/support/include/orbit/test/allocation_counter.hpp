// Counts heap calls (malloc, calloc, realloc, aligned allocations, free, every operator new/delete)
// made by the current thread while an AllocationCounter is alive on it. Used to prove that
// real-time code paths allocate nothing (DESIGN §3).
//
// Normal builds interpose the allocator functions in the test executable (and forward to glibc's
// __libc_* functions). Under AddressSanitizer the sanitizer owns malloc, so the library installs
// the sanitizer's malloc/free hooks instead; counting keeps working in both. realloc(p, n) of a
// non-null p counts as one allocation plus one deallocation in both.
#pragma once

namespace orbit::test {

class AllocationCounter {
 public:
  AllocationCounter() noexcept;  // starts counting on this thread
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  // Calls made by this thread since construction (nested counters see every call too).
  long allocations() const noexcept;
  long deallocations() const noexcept;

 private:
  long alloc_start_;
  long free_start_;
};

// Allocations counted on this thread so far (only while some AllocationCounter was alive on it).
long allocation_count() noexcept;
long deallocation_count() noexcept;

// "interposition" or "sanitizer-hooks"; "none" if neither could be installed (counts stay 0).
const char* allocation_counting_mechanism() noexcept;

}  // namespace orbit::test
