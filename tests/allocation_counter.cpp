#include "tests/allocation_counter.h"

#include <atomic>
#include <cstddef>

// glibc's allocator entry points, used by the interposed functions below.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<std::int64_t> allocations{0};
inline void Note() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// Interpose the C allocator: operator new, Eigen, SUNDIALS and Simbody all allocate through these.
extern "C" {
void* malloc(std::size_t size) {
  Note();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  Note();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  Note();
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  Note();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Note();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  Note();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;
}
}

namespace idlearn::testing {

ScopedAllocationCounter::ScopedAllocationCounter() {
  allocations.store(0);
  counting.store(true);
}
ScopedAllocationCounter::~ScopedAllocationCounter() { counting.store(false); }
std::int64_t ScopedAllocationCounter::count() const { return allocations.load(); }

}  // namespace idlearn::testing
