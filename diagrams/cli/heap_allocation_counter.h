#pragma once
/// @file
/// Counts the program's heap allocations (for `idlearn bench-tick`): the C allocator's entry points are
/// interposed in the application (never in a library, so no user of the libraries gets a replaced malloc).

#include <cstdint>

namespace idlearn {

/// Counts every heap allocation (malloc, calloc, realloc, the aligned allocations and thus operator new) by
/// any thread of the program between construction and count(). Not nestable. Under AddressSanitizer,
/// ThreadSanitizer or LeakSanitizer, which bring their own allocator, it counts through the sanitizer's
/// allocator hooks instead of interposing malloc.
class HeapAllocationCounter {
 public:
  HeapAllocationCounter();
  ~HeapAllocationCounter();
  HeapAllocationCounter(const HeapAllocationCounter&) = delete;
  HeapAllocationCounter& operator=(const HeapAllocationCounter&) = delete;

  /// Allocations made so far inside this scope.
  std::int64_t count() const;
};

}  // namespace idlearn
