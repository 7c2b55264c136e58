#pragma once
/// Heap allocations counted at malloc level, for the allocation tests of this
/// executable only: counting_allocator.cpp defines malloc, calloc, realloc,
/// posix_memalign, aligned_alloc and memalign over glibc's own, so operator
/// new, Eigen's aligned_malloc and OpenCV's fastMalloc are all seen.
#include <cstddef>

namespace skidvio::test {

/// Allocations (malloc family, realloc included) since the program began.
std::size_t heapAllocations();
/// Bytes allocated and not yet freed (malloc_usable_size of each block).
long long liveHeapBytes();

/// Allocations made while it is alive.
class AllocationCounter {
 public:
  AllocationCounter() : start_(heapAllocations()) {}
  std::size_t count() const { return heapAllocations() - start_; }

 private:
  std::size_t start_;
};

}  // namespace skidvio::test
