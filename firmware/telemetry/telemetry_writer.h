#pragma once
// Drains the telemetry ring on its own thread: writes the CSV and/or keeps the records in
// memory (for tests and the summary). The loop only ever calls push(), which is wait-free;
// when the writer falls behind, records are dropped and counted, never waited for.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "firmware/telemetry/spsc_ring.h"
#include "firmware/telemetry/telemetry_record.h"

namespace llrr::firmware {

struct TelemetryOptions {
  std::size_t ring_capacity = 8192;
  std::string csv_path;         // empty: no file
  bool keep_in_memory = false;  // collect every drained record in records()
  std::size_t expected_records = 0;  // reserve for the in-memory copy
};

class TelemetryWriter {
 public:
  // Non-real-time: allocates the ring, opens the CSV and writes its header. Throws
  // std::runtime_error naming the file when it cannot be created.
  explicit TelemetryWriter(const TelemetryOptions& options);
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  // Non-real-time: starts the consumer thread.
  void start();
  // Real-time, wait-free, no allocation: false (and counted) when the ring is full.
  bool push(const TelemetryRecord& r) noexcept { return ring_.push(r); }
  // Non-real-time: drains what is left, joins the thread, closes the file. Idempotent.
  void stop();

  // For tests: a paused consumer takes nothing from the ring (simulates a stalled disk).
  void set_paused(bool paused) noexcept { paused_.store(paused, std::memory_order_relaxed); }

  std::uint64_t dropped() const noexcept { return ring_.dropped(); }
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  bool write_failed() const noexcept { return write_failed_.load(std::memory_order_relaxed); }
  std::size_t ring_capacity() const noexcept { return ring_.capacity(); }
  // Valid after stop().
  const std::vector<TelemetryRecord>& records() const noexcept { return records_; }
  std::vector<TelemetryRecord> take_records() noexcept { return std::move(records_); }

 private:
  void run();
  std::size_t drain();

  TelemetryOptions options_;
  SpscRing<TelemetryRecord> ring_;
  std::FILE* file_ = nullptr;
  std::vector<TelemetryRecord> records_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> paused_{false};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> write_failed_{false};
};

}  // namespace llrr::firmware
