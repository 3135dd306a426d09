#pragma once
// Counts heap allocations made by the calling thread (malloc, calloc, realloc
// and operator new, replaced in alloc_counter.cpp: Eigen allocates through
// malloc), to prove the real-time path allocation-free.
#include <cstddef>

namespace omniwbc::test {

std::size_t allocationCount() noexcept;

/// Allocations made between construction and count().
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()) {}
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace omniwbc::test
