#pragma once
// The record of every fault, kept whatever happens to the telemetry ring: the loop copies
// each record into a preallocated history; when a fault starts (a new firmware fault bit, a
// new drive fault bit, or the FAULT state entered), the history's last `before_records`
// (the fault's own record included) are frozen and the next `after_records` are captured
// after them; a further fault during the capture extends it. Captures live in `windows`
// fixed slots; a capture longer than a slot continues seamlessly in the next one; when the
// slots are used up, what could not be kept is counted (lost()).
// record() is real-time (wait-free, no allocation, one record copy; the loop thread only).
// The read-out is valid once the producer has stopped.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "firmware/telemetry/telemetry_record.h"

namespace llrr::firmware {

struct FaultWindowOptions {
  std::size_t before_records = 2000;  // history kept up to and including a fault's record
  std::size_t after_records = 2000;   // records kept after the last fault of a window
  std::size_t windows = 4;            // slots of before + after records each
};

class FaultWindowRecorder {
 public:
  // Non-real-time: allocates windows x (before + after) records. before_records >= 1.
  explicit FaultWindowRecorder(const FaultWindowOptions& options);

  // Real-time, loop thread only.
  void record(const TelemetryRecord& r) noexcept;

  // After the producer stopped: every kept record, in time order.
  std::vector<TelemetryRecord> records() const;
  // [t_first_s, t_last_s] of each window (continuous captures joined).
  std::vector<std::pair<double, double>> windows() const;
  std::uint64_t faults() const noexcept { return faults_; }  // fault starts seen
  std::uint64_t lost() const noexcept { return lost_; }      // records no slot was left for

 private:
  struct Slot {
    std::uint64_t count = 0;         // records ever written into the slot (a ring of slot_size_)
    std::uint64_t protect_from = 0;  // first kept record (index in that stream)
    bool captured = false;
    bool continues_previous = false;  // a capture that overflowed the slot before
  };
  bool starts_fault(const TelemetryRecord& r) noexcept;
  void store_history(const TelemetryRecord& r) noexcept;
  void store_captured(const TelemetryRecord& r) noexcept;
  TelemetryRecord& at(std::size_t slot, std::uint64_t index) noexcept {
    return storage_[slot * slot_size_ + static_cast<std::size_t>(index % slot_size_)];
  }
  const TelemetryRecord& at(std::size_t slot, std::uint64_t index) const noexcept {
    return storage_[slot * slot_size_ + static_cast<std::size_t>(index % slot_size_)];
  }

  FaultWindowOptions options_;
  std::size_t slot_size_;
  std::unique_ptr<TelemetryRecord[]> storage_;
  std::vector<Slot> slots_;
  std::size_t current_ = 0;  // slot the history (or the capture) goes into
  bool capturing_ = false;
  std::uint64_t remaining_ = 0;  // records still to capture
  std::uint64_t faults_ = 0;
  std::uint64_t lost_ = 0;
  std::uint32_t prev_fault_bits_ = 0;
  std::array<std::uint16_t, hal::kJointCount> prev_drive_faults_{};
  bool prev_fault_state_ = false;
};

}  // namespace llrr::firmware
