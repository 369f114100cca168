#include "tests/support/allocation_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

thread_local bool t_armed = false;
std::atomic<std::uint64_t> g_count{0};

// noinline: GCC otherwise inlines the free() of a replaced delete next to a call of the
// replaced new and warns of a mismatched pair (-Wmismatched-new-delete), which they are not.
[[gnu::noinline]] void* counted_alloc(std::size_t n) noexcept {
  if (t_armed) g_count.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}

}  // namespace

namespace llrr::test {
void arm_allocation_counter(bool armed) noexcept { t_armed = armed; }
std::uint64_t allocation_count() noexcept { return g_count.load(std::memory_order_relaxed); }
}  // namespace llrr::test

[[gnu::noinline]] void* operator new(std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) {
  if (void* p = counted_alloc(n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
[[gnu::noinline]] void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
