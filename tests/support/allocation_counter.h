#pragma once
// A test binary that links llrr_test_allocation_counter counts every heap allocation: operator
// new in all its forms and the C allocator (malloc, calloc, realloc, aligned_alloc,
// posix_memalign, memalign, valloc), the proof that real-time code never allocates. Only
// threads that armed the counter are counted (a session's loop thread, not its telemetry
// writer). Plain builds define the C functions in the binary (forwarding to glibc's
// __libc_malloc...); under ASan, which owns malloc, its allocator hook counts instead
// (allocation_counter.cpp).
#include <cstdint>

namespace llrr::test {

// Arms or disarms counting on the calling thread. Real-time safe.
void arm_allocation_counter(bool armed) noexcept;
// Heap allocations made on armed threads since the program started.
std::uint64_t allocation_count() noexcept;

// Counts the allocations of the calling thread while it lives.
class CountAllocations {
 public:
  CountAllocations() noexcept : start_(allocation_count()) { arm_allocation_counter(true); }
  ~CountAllocations() { arm_allocation_counter(false); }
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  std::uint64_t count() const noexcept { return allocation_count() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace llrr::test
