#include "diagrams/cli/heap_allocation_counter.h"

#include <atomic>
#include <cstddef>
#include <cstdlib>

// A sanitizer that brings its own allocator (AddressSanitizer,
// ThreadSanitizer, LeakSanitizer: IDLEARN_SANITIZER_ALLOCATOR) intercepts malloc and free, so under one the
// counter registers a malloc hook with the sanitizer's allocator; without one, the C allocator is interposed.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(IDLEARN_SANITIZER_ALLOCATOR)
#define IDLEARN_COUNT_WITH_SANITIZER_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define IDLEARN_COUNT_WITH_SANITIZER_HOOKS 1
#endif
#endif

namespace {
std::atomic<bool> counting{false};
std::atomic<std::int64_t> allocations{0};
inline void Note() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(IDLEARN_COUNT_WITH_SANITIZER_HOOKS)

// From <sanitizer/allocator_interface.h>: the sanitizer's allocator calls malloc_hook after every
// allocation and free_hook before every deallocation. Returns 0 if no hook slot is left.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void CountAllocation(const volatile void*, std::size_t) { Note(); }
void IgnoreDeallocation(const volatile void*) {}
void InstallHooksOnce() {
  static const bool installed = __sanitizer_install_malloc_and_free_hooks(&CountAllocation, &IgnoreDeallocation) != 0;
  if (!installed) std::abort();  // a counter that cannot count would report zero allocations
}
}  // namespace

#else

// glibc's allocator entry points, used by the interposed functions below.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
void InstallHooksOnce() {}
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
  return *out ? 0 : 12;  // ENOMEM
}
}

#endif

namespace idlearn {

HeapAllocationCounter::HeapAllocationCounter() {
  InstallHooksOnce();
  allocations.store(0);
  counting.store(true);
}
HeapAllocationCounter::~HeapAllocationCounter() { counting.store(false); }
std::int64_t HeapAllocationCounter::count() const { return allocations.load(); }

}  // namespace idlearn
