#pragma once
// Lock-free single-producer/single-consumer ring of trivially copyable records. The producer
// (the control loop) never blocks and never allocates: a full ring drops the record and counts
// it. Storage is allocated once by the constructor (not real-time).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>

namespace llrr::firmware {

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  // Non-real-time. `capacity` is rounded up to a power of two (at least 2).
  explicit SpscRing(std::size_t capacity) : capacity_(round_up(capacity)), mask_(capacity_ - 1),
                                            slots_(std::make_unique<T[]>(capacity_)) {}

  // Producer side, real-time: copies `item` in, or counts a drop when full. Wait-free.
  bool push(const T& item) noexcept {
    if (try_push(item)) return true;
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  // Producer side, real-time: like push() but a full ring is not counted (the caller retries
  // or counts). Wait-free.
  bool try_push(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= capacity_) return false;
    slots_[head & mask_] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side: copies the oldest record out; false when empty. Wait-free.
  bool pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const noexcept { return capacity_; }
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  std::size_t size() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  static std::size_t round_up(std::size_t n) {
    std::size_t c = 2;
    while (c < n) c <<= 1;
    return c;
  }

  const std::size_t capacity_;
  const std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  // Separate cache lines: the producer writes head_, the consumer tail_.
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace llrr::firmware
