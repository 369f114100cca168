#include "tests/support/allocation_counter.h"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

// Two ways to see every heap allocation of an armed thread: operator new, new[] and their
// aligned and nothrow forms, and the C allocator (malloc, calloc, realloc and the aligned
// variants), which C code and the C++ runtime call directly.
//  - Plain build (glibc): the C allocation functions are defined here, in the test binary,
//    so they take precedence over libc's; they count and forward to glibc's own entry points
//    (__libc_malloc...). operator new is replaced and allocates through malloc: one count.
//  - ASan build: ASan owns malloc (its allocator must see every block it is asked to free),
//    so nothing is redefined; its allocator hook, which it calls for every allocation it
//    makes (new, malloc, calloc, realloc, aligned), does the counting instead.
#if defined(__SANITIZE_ADDRESS__)
#define LLRR_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LLRR_ASAN 1
#endif
#endif

namespace {

thread_local bool t_armed = false;
std::atomic<std::uint64_t> g_count{0};

void count() noexcept {
  if (t_armed) g_count.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

#if defined(LLRR_ASAN)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) { count(); }
void on_free(const volatile void*) {}
[[maybe_unused]] const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(&on_malloc, &on_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t alignment, std::size_t n);
void* __libc_valloc(std::size_t n);
void* __libc_pvalloc(std::size_t n);

void* malloc(std::size_t n) noexcept {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  // glibc's own checks: a power of two and a multiple of sizeof(void*).
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0 || alignment == 0) return 22;  // EINVAL
  count();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* valloc(std::size_t n) noexcept {
  count();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) noexcept {
  count();
  return __libc_pvalloc(n);
}
}  // extern "C"
#endif

namespace llrr::test {
void arm_allocation_counter(bool armed) noexcept { t_armed = armed; }
std::uint64_t allocation_count() noexcept { return g_count.load(std::memory_order_relaxed); }
}  // namespace llrr::test

namespace {
// noinline: GCC otherwise inlines the free() of a replaced delete next to a call of the
// replaced new and warns of a mismatched pair (-Wmismatched-new-delete), which they are not.
// Counted by malloc (or ASan's hook) itself.
[[gnu::noinline]] void* new_alloc(std::size_t n) noexcept { return malloc(n == 0 ? 1 : n); }
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t n) {
  if (void* p = new_alloc(n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) {
  if (void* p = new_alloc(n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return new_alloc(n); }
[[gnu::noinline]] void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return new_alloc(n); }
[[gnu::noinline]] void operator delete(void* p) noexcept { free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { free(p); }
