#include "allocation/counting_allocator.h"

#include <atomic>
#include <cerrno>
#include <cstddef>

#include <malloc.h>

// glibc's allocator under its internal names: the definitions below take
// the public names for this executable and forward to them.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}

namespace {
std::atomic<std::size_t> g_allocations{0};
std::atomic<long long> g_live_bytes{0};
void counted() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
// Every block's usable size, added when it is handed out and taken off when
// it is freed, so the sum is exact whatever size was asked for.
void* live(void* p) {
  if (p) g_live_bytes.fetch_add(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  return p;
}
void released(void* p) {
  if (p) g_live_bytes.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
}
}  // namespace

namespace skidvio::test {
std::size_t heapAllocations() { return g_allocations.load(std::memory_order_relaxed); }
long long liveHeapBytes() { return g_live_bytes.load(std::memory_order_relaxed); }
}  // namespace skidvio::test

extern "C" {
void* malloc(std::size_t size) {
  counted();
  return live(__libc_malloc(size));
}
void* calloc(std::size_t n, std::size_t size) {
  counted();
  return live(__libc_calloc(n, size));
}
void* realloc(void* p, std::size_t size) {
  counted();
  released(p);
  return live(__libc_realloc(p, size));
}
void* memalign(std::size_t alignment, std::size_t size) {
  counted();
  return live(__libc_memalign(alignment, size));
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  counted();
  return live(__libc_memalign(alignment, size));
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  counted();
  void* p = live(__libc_memalign(alignment, size));
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) {
  released(p);
  __libc_free(p);
}
}
