// Allocation counting by interposition (or sanitizer hooks under ASan); see allocation_counter.hpp.
#include "orbit/test/allocation_counter.hpp"

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

// Plain thread-local integers: no constructors, static TLS in the executable, so touching them from
// inside malloc can never allocate or recurse.
thread_local long t_depth = 0;
thread_local long t_allocs = 0;
thread_local long t_frees = 0;

inline void count_alloc() noexcept {
  if (t_depth > 0) {
    ++t_allocs;
  }
}
inline void count_free() noexcept {
  if (t_depth > 0) {
    ++t_frees;
  }
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__)

// NOLINTNEXTLINE(bugprone-reserved-identifier): the sanitizer runtime's interface
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void* /*p*/, std::size_t /*n*/) {
  count_alloc();
}
void on_free(const volatile void* p) {
  if (p != nullptr) {
    count_free();
  }
}
const bool g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0;
}  // namespace

const char* orbit::test::allocation_counting_mechanism() noexcept {
  return g_hooks_installed ? "sanitizer-hooks" : "none";
}

#else  // interposition

// glibc's allocator entry points, which the interposed functions forward to.
extern "C" {
// NOLINTBEGIN(bugprone-reserved-identifier): glibc's own names
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
// NOLINTEND(bugprone-reserved-identifier)

void* malloc(std::size_t n) {
  count_alloc();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count_alloc();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  // Counted as a new block plus the release of the old one, as the sanitizer hooks see it.
  count_alloc();
  if (p != nullptr) {
    count_free();
  }
  return __libc_realloc(p, n);
}
void free(void* p) {
  if (p != nullptr) {
    count_free();
  }
  __libc_free(p);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count_alloc();
  return __libc_memalign(alignment, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  count_alloc();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  count_alloc();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) {
    return 22;  // EINVAL
  }
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr && n != 0) {
    return 12;  // ENOMEM
  }
  *out = p;
  return 0;
}
}  // extern "C"

namespace {
void* counted_new(std::size_t n) noexcept {
  count_alloc();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* counted_new_aligned(std::size_t n, std::align_val_t al) noexcept {
  count_alloc();
  return __libc_memalign(static_cast<std::size_t>(al), n == 0 ? 1 : n);
}
void counted_delete(void* p) noexcept {
  if (p != nullptr) {
    count_free();
  }
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t n) {
  if (void* p = counted_new(n)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_new(n)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return counted_new(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return counted_new(n);
}
void* operator new(std::size_t n, std::align_val_t al) {
  if (void* p = counted_new_aligned(n, al)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) {
  if (void* p = counted_new_aligned(n, al)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return counted_new_aligned(n, al);
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  return counted_new_aligned(n, al);
}
void operator delete(void* p) noexcept {
  counted_delete(p);
}
void operator delete[](void* p) noexcept {
  counted_delete(p);
}
void operator delete(void* p, std::size_t) noexcept {
  counted_delete(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  counted_delete(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  counted_delete(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  counted_delete(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  counted_delete(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  counted_delete(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  counted_delete(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  counted_delete(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  counted_delete(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  counted_delete(p);
}

const char* orbit::test::allocation_counting_mechanism() noexcept {
  return "interposition";
}

#endif

namespace orbit::test {

AllocationCounter::AllocationCounter() noexcept : alloc_start_(t_allocs), free_start_(t_frees) {
  ++t_depth;
}
AllocationCounter::~AllocationCounter() {
  --t_depth;
}
long AllocationCounter::allocations() const noexcept {
  return t_allocs - alloc_start_;
}
long AllocationCounter::deallocations() const noexcept {
  return t_frees - free_start_;
}
long allocation_count() noexcept {
  return t_allocs;
}
long deallocation_count() noexcept {
  return t_frees;
}

}  // namespace orbit::test
