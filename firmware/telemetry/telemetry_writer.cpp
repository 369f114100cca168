#include "firmware/telemetry/telemetry_writer.h"

#include <pthread.h>
#include <sched.h>

#include <cstring>

#include "firmware/telemetry/telemetry_csv.h"
#include "sim/files/atomic_file.h"

namespace llrr::firmware {
namespace {

constexpr std::size_t kChunkBytes = 256 * 1024;

}  // namespace

TelemetryWriter::TelemetryWriter(const TelemetryOptions& options)
    : options_(options), ring_(options.ring_capacity), fault_window_(options.fault_window) {
  if (!options_.csv_path.empty()) {
    file_ = std::make_unique<sim::files::AtomicFile>(options_.csv_path, 4096);
    chunk_.resize(kChunkBytes);
    file_->write(telemetry_csv_header() + "\n");
  }
  if (options_.keep_in_memory) records_.reserve(options_.expected_records);
}

TelemetryWriter::~TelemetryWriter() { stop(); }

std::string TelemetryWriter::start() {
  if (running_.exchange(true)) return {};
  thread_ = std::thread([this] { run(); });
  std::string warning;
  if (options_.avoid_cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_ISSET(options_.avoid_cpu, &set) && CPU_COUNT(&set) > 1) {
      CPU_CLR(options_.avoid_cpu, &set);
      if (const int err = pthread_setaffinity_np(thread_.native_handle(), sizeof(set), &set); err != 0) {
        warning = std::string("telemetry writer: keeping it off CPU ") + std::to_string(options_.avoid_cpu) +
                  " refused (" + std::strerror(err) + ")";
      }
    }
  }
  if (options_.writer_fifo_priority <= 0) return warning;
  sched_param sp{};
  sp.sched_priority = options_.writer_fifo_priority;
  const int err = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);
  if (err == 0) return warning;
  return (warning.empty() ? "" : warning + "; ") + "telemetry writer: SCHED_FIFO " +
         std::to_string(options_.writer_fifo_priority) + " refused (" + std::strerror(err) +
         "); it competes with every other process for the CPU";
}

bool TelemetryWriter::writer_may_run_on(int cpu) noexcept {
  if (!thread_.joinable() || cpu < 0) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(thread_.native_handle(), sizeof(set), &set) != 0) return false;
  return CPU_ISSET(cpu, &set);
}

bool TelemetryWriter::push(const TelemetryRecord& r) noexcept {
  fault_window_.record(r);
  if (ring_.try_push(r)) {
    dropping_ = false;
    return true;
  }
  if (options_.wait_when_full) {
    while (running_.load(std::memory_order_acquire) && !paused_.load(std::memory_order_relaxed)) {
      std::this_thread::sleep_for(std::chrono::microseconds(20));
      if (ring_.try_push(r)) {
        dropping_ = false;
        return true;
      }
    }
  }
  note_drop(r.t_s);
  return false;
}

void TelemetryWriter::note_drop(double t_s) noexcept {
  dropped_.fetch_add(1, std::memory_order_relaxed);
  if (!dropping_ && drop_count_ < drops_.size()) {
    drops_[drop_count_++] = DropInterval{t_s, t_s, 0};
  }
  dropping_ = true;
  DropInterval& d = drops_[drop_count_ - 1];
  d.t_last_s = t_s;
  ++d.records;
}

std::vector<DropInterval> TelemetryWriter::dropped_intervals() const {
  return std::vector<DropInterval>(drops_.begin(), drops_.begin() + static_cast<std::ptrdiff_t>(drop_count_));
}

void TelemetryWriter::fail(const std::string& error) {
  if (write_failed_.load(std::memory_order_relaxed)) return;
  write_error_ = error;
  write_failed_.store(true, std::memory_order_release);
  file_.reset();  // removes the temporary: no partial telemetry.csv
  sim::files::remove_stale(options_.csv_path);
}

void TelemetryWriter::flush_chunk() {
  if (chunk_used_ == 0) return;
  const std::size_t n = chunk_used_;
  chunk_used_ = 0;
  if (file_ == nullptr) return;
  try {
    file_->write(std::string_view(chunk_.data(), n));
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

std::size_t TelemetryWriter::drain() {
  std::size_t n = 0;
  TelemetryRecord r;
  while (ring_.pop(r)) {
    if (file_ != nullptr) {
      if (chunk_.size() - chunk_used_ < kTelemetryCsvRowMaxChars) flush_chunk();
      chunk_used_ += format_telemetry_csv_row(chunk_.data() + chunk_used_, r);
    }
    if (options_.keep_in_memory) records_.push_back(r);
    ++n;
  }
  written_.fetch_add(n, std::memory_order_relaxed);
  return n;
}

void TelemetryWriter::run() {
  // Polling keeps the producer free of any wake-up call (no futex, no lock in the loop).
  const auto idle = options_.wait_when_full ? std::chrono::duration_cast<std::chrono::microseconds>(kVirtualTimePoll)
                                            : std::chrono::duration_cast<std::chrono::microseconds>(kRealtimePoll);
  while (running_.load(std::memory_order_acquire)) {
    if (paused_.load(std::memory_order_relaxed) || drain() == 0) std::this_thread::sleep_for(idle);
  }
}

void TelemetryWriter::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  if (!paused_.load(std::memory_order_relaxed)) drain();
  flush_chunk();
  if (file_ != nullptr) {
    try {
      file_->commit();
    } catch (const std::exception& e) {
      fail(e.what());
    }
    file_.reset();
  }
}

}  // namespace llrr::firmware
