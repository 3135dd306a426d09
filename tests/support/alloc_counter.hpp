#pragma once
// Counts heap allocations made by the calling thread (malloc, calloc, realloc
// and operator new, replaced in alloc_counter.cpp: Eigen allocates through
// malloc), to prove the real-time path allocation-free.
#include <cstddef>

namespace omniwbc::test {

std::size_t allocationCount() noexcept;
/// Bytes requested by those allocations (a realloc counts its new size).
std::size_t allocatedBytes() noexcept;

/// Allocations made between construction and count().
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()), start_bytes_(allocatedBytes()) {}
  std::size_t count() const { return allocationCount() - start_; }
  std::size_t bytes() const { return allocatedBytes() - start_bytes_; }

 private:
  std::size_t start_, start_bytes_;
};

}  // namespace omniwbc::test
