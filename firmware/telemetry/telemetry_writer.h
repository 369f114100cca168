#pragma once
// Drains the telemetry ring on its own thread: writes the CSV (atomically: a temporary next
// to it, renamed into place by stop()) and/or keeps the records in memory (for tests and the
// summary). The loop only ever calls push().
//
// Full ring: in real time push() never waits: the record is dropped, counted, and the time
// it was lost noted (dropped_intervals()). In virtual time (`wait_when_full`: no deadline to
// miss) push() waits for the writer to make room, so nothing is lost however slow the disk;
// except while the consumer is paused, which would never end. Either way every record also
// goes through the fault-window recorder, so the seconds around each fault are kept even
// when the ring overflows.
//
// The writer formats rows without allocating (to_chars into a 256 KiB chunk) and writes the
// chunk in one write(); it polls the ring (kRealtimePoll in real time: the loop never makes a
// wake-up call) and, asked to, runs at a SCHED_FIFO priority of its own (below the loop's).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "firmware/telemetry/fault_window.h"
#include "firmware/telemetry/spsc_ring.h"
#include "firmware/telemetry/telemetry_record.h"

namespace llrr::sim::files {
class AtomicFile;
}  // namespace llrr::sim::files

namespace llrr::firmware {

struct TelemetryOptions {
  std::size_t ring_capacity = 8192;
  std::string csv_path;         // empty: no file
  bool keep_in_memory = false;  // collect every drained record in records()
  std::size_t expected_records = 0;  // reserve for the in-memory copy
  bool wait_when_full = false;  // virtual time: push() waits for room instead of dropping
  int writer_fifo_priority = 0;  // > 0: the writer thread asks for SCHED_FIFO at this priority
  // >= 0: the loop's CPU; the writer runs on every other online CPU (when there is one), so
  // its disk writes never compete with the loop for its CPU.
  int avoid_cpu = -1;
  FaultWindowOptions fault_window;
};

struct DropInterval {
  double t_first_s = 0.0;  // loop time of the first and last record lost in a row
  double t_last_s = 0.0;
  std::uint64_t records = 0;
};

class TelemetryWriter {
 public:
  // How long the writer sleeps on an empty ring in real time (the ring must hold more).
  static constexpr std::chrono::milliseconds kRealtimePoll{5};
  static constexpr std::chrono::microseconds kVirtualTimePoll{200};
  // Drop intervals noted one by one; later losses extend the last one.
  static constexpr std::size_t kMaxDropIntervals = 64;

  // Non-real-time: allocates the ring and the fault windows, creates the CSV's temporary and
  // writes its header. Throws sim::files::FileError naming the file when it cannot.
  explicit TelemetryWriter(const TelemetryOptions& options);
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  // Non-real-time: starts the consumer thread. Returns a warning when the requested
  // SCHED_FIFO priority or CPU placement was refused (empty otherwise).
  std::string start();
  // Non-real-time: whether the running writer thread may be scheduled on `cpu`.
  bool writer_may_run_on(int cpu) noexcept;
  // Real-time, loop thread only, no allocation. True when the record is in the ring. Never
  // blocks unless `wait_when_full` (virtual time), where it sleeps until there is room.
  bool push(const TelemetryRecord& r) noexcept;
  // Non-real-time: drains what is left, joins the thread, commits the CSV. Idempotent.
  void stop();

  // For tests: a paused consumer takes nothing from the ring (simulates a stalled disk).
  void set_paused(bool paused) noexcept { paused_.store(paused, std::memory_order_relaxed); }

  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  // The CSV could not be written: "cannot write PATH: REASON" (valid after stop()).
  bool write_failed() const noexcept { return write_failed_.load(std::memory_order_acquire); }
  const std::string& write_error() const noexcept { return write_error_; }
  std::size_t ring_capacity() const noexcept { return ring_.capacity(); }
  // Valid after stop().
  std::vector<DropInterval> dropped_intervals() const;
  const FaultWindowRecorder& fault_window() const noexcept { return fault_window_; }
  const std::vector<TelemetryRecord>& records() const noexcept { return records_; }
  std::vector<TelemetryRecord> take_records() noexcept { return std::move(records_); }

 private:
  void run();
  std::size_t drain();
  void flush_chunk();
  void fail(const std::string& error);
  void note_drop(double t_s) noexcept;

  TelemetryOptions options_;
  SpscRing<TelemetryRecord> ring_;
  FaultWindowRecorder fault_window_;
  std::unique_ptr<sim::files::AtomicFile> file_;
  std::vector<char> chunk_;
  std::size_t chunk_used_ = 0;
  std::vector<TelemetryRecord> records_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> paused_{false};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> write_failed_{false};
  std::string write_error_;
  // Producer side only (read after stop()).
  std::array<DropInterval, kMaxDropIntervals> drops_{};
  std::size_t drop_count_ = 0;
  bool dropping_ = false;
};

}  // namespace llrr::firmware
