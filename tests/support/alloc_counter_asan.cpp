// The allocation counter of the sanitizer build (OMNIWBC_SANITIZE, in place of
// alloc_counter.cpp): AddressSanitizer owns malloc and operator new, so the
// counter cannot replace them; it counts through ASan's allocation hooks,
// which see every allocation of the process (malloc, calloc, realloc, operator
// new, Eigen's aligned_malloc) once each.
#include "support/alloc_counter.hpp"

// The sanitizer runtime's hook API (<sanitizer/allocator_interface.h>, which
// Debian's g++ does not ship): at most 5 pairs of hooks, called on every
// allocation and deallocation of the process.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*on_malloc)(const volatile void*, std::size_t),
                                                         void (*on_free)(const volatile void*));

namespace {
thread_local std::size_t g_allocations = 0;
thread_local std::size_t g_bytes = 0;

void onAllocation(const volatile void*, std::size_t n) {
  ++g_allocations;
  g_bytes += n;
}
void onDeallocation(const volatile void*) {}

const int g_installed = __sanitizer_install_malloc_and_free_hooks(&onAllocation, &onDeallocation);
}  // namespace

namespace omniwbc::test {
std::size_t allocationCount() noexcept { return g_allocations + static_cast<std::size_t>(g_installed * 0); }
std::size_t allocatedBytes() noexcept { return g_bytes; }
}  // namespace omniwbc::test
