#include "firmware/telemetry/telemetry_writer.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "firmware/telemetry/telemetry_csv.h"

namespace llrr::firmware {

TelemetryWriter::TelemetryWriter(const TelemetryOptions& options) : options_(options), ring_(options.ring_capacity) {
  if (!options_.csv_path.empty()) {
    file_ = std::fopen(options_.csv_path.c_str(), "w");
    if (file_ == nullptr) {
      throw std::runtime_error("cannot create telemetry file " + options_.csv_path + ": " + std::strerror(errno));
    }
    const std::string header = telemetry_csv_header() + "\n";
    std::fputs(header.c_str(), file_);
  }
  if (options_.keep_in_memory) records_.reserve(options_.expected_records);
}

TelemetryWriter::~TelemetryWriter() { stop(); }

void TelemetryWriter::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

std::size_t TelemetryWriter::drain() {
  std::size_t n = 0;
  TelemetryRecord r;
  while (ring_.pop(r)) {
    if (file_ != nullptr && !write_telemetry_csv_row(file_, r)) write_failed_.store(true, std::memory_order_relaxed);
    if (options_.keep_in_memory) records_.push_back(r);
    ++n;
  }
  written_.fetch_add(n, std::memory_order_relaxed);
  return n;
}

void TelemetryWriter::run() {
  // Polling keeps the producer free of any wake-up call (no futex, no lock in the loop).
  while (running_.load(std::memory_order_acquire)) {
    if (paused_.load(std::memory_order_relaxed) || drain() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

void TelemetryWriter::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  if (!paused_.load(std::memory_order_relaxed)) drain();
  if (file_ != nullptr) {
    if (std::fclose(file_) != 0) write_failed_.store(true, std::memory_order_relaxed);
    file_ = nullptr;
  }
}

}  // namespace llrr::firmware
