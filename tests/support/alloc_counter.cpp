#include "support/alloc_counter.hpp"

#include <cstdlib>
#include <new>

// Counts both ways to the heap: the C allocation functions, which Eigen's
// aligned_malloc uses for every dynamic matrix, and operator new. malloc,
// calloc and realloc are defined here, in the executable, so they take the
// place of the C library's for every caller in the process (ELF symbol
// interposition); they count and forward to glibc's own entry points. operator
// new is replaced too and forwards to __libc_malloc, so one allocation counts once.
extern "C" {
void* __libc_malloc(std::size_t n) noexcept;
void* __libc_calloc(std::size_t n, std::size_t size) noexcept;
void* __libc_realloc(void* p, std::size_t n) noexcept;
}

namespace {
thread_local std::size_t g_allocations = 0;
thread_local std::size_t g_bytes = 0;
}

namespace omniwbc::test {
std::size_t allocationCount() noexcept { return g_allocations; }
std::size_t allocatedBytes() noexcept { return g_bytes; }
}  // namespace omniwbc::test

extern "C" {
void* malloc(std::size_t n) noexcept {
  ++g_allocations;
  g_bytes += n;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  ++g_allocations;
  g_bytes += n * size;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  ++g_allocations;
  g_bytes += n;
  return __libc_realloc(p, n);
}
}

void* operator new(std::size_t n) {
  ++g_allocations;
  g_bytes += n;
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  g_bytes += n;
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
  ++g_allocations;
  g_bytes += n;
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
