#include "firmware/telemetry/fault_window.h"

#include <algorithm>

#include "firmware/safety/supervisor.h"

namespace llrr::firmware {

FaultWindowRecorder::FaultWindowRecorder(const FaultWindowOptions& options)
    : options_(options), slot_size_(std::max<std::size_t>(options.before_records, 1) + options.after_records) {
  options_.before_records = std::max<std::size_t>(options.before_records, 1);
  storage_ = std::make_unique<TelemetryRecord[]>(slot_size_ * options_.windows);
  slots_.resize(options_.windows);
}

bool FaultWindowRecorder::starts_fault(const TelemetryRecord& r) noexcept {
  bool fresh = (r.fault_bits & ~prev_fault_bits_) != 0;
  for (std::size_t j = 0; j < r.drive_faults.size(); ++j) {
    fresh = fresh || (r.drive_faults[j] & ~prev_drive_faults_[j]) != 0;
  }
  const bool in_fault = r.state == static_cast<std::uint8_t>(SafetyState::kFault);
  fresh = fresh || (in_fault && !prev_fault_state_);
  prev_fault_bits_ = r.fault_bits;
  prev_drive_faults_ = r.drive_faults;
  prev_fault_state_ = in_fault;
  return fresh;
}

void FaultWindowRecorder::record(const TelemetryRecord& r) noexcept {
  if (starts_fault(r)) {
    ++faults_;
    if (!capturing_ && current_ < slots_.size()) {
      Slot& s = slots_[current_];
      // The last before_records - 1 records of the history, then this one.
      s.protect_from = s.count >= options_.before_records - 1 ? s.count - (options_.before_records - 1) : 0;
      s.captured = true;
    }
    capturing_ = true;
    remaining_ = options_.after_records + 1;  // + the fault's own record
  }
  if (!capturing_) {
    store_history(r);
    return;
  }
  store_captured(r);
  if (--remaining_ == 0) {
    capturing_ = false;
    ++current_;  // the next window's history starts after this one: no record kept twice
  }
}

void FaultWindowRecorder::store_history(const TelemetryRecord& r) noexcept {
  if (current_ >= slots_.size()) return;
  Slot& s = slots_[current_];
  at(current_, s.count) = r;
  ++s.count;
}

void FaultWindowRecorder::store_captured(const TelemetryRecord& r) noexcept {
  if (current_ >= slots_.size()) {
    ++lost_;
    return;
  }
  if (slots_[current_].count - slots_[current_].protect_from == slot_size_) {
    ++current_;  // full of kept records: continue in the next slot
    if (current_ >= slots_.size()) {
      ++lost_;
      return;
    }
    Slot& next = slots_[current_];
    next = Slot{};
    next.captured = true;
    next.continues_previous = true;
  }
  Slot& s = slots_[current_];
  at(current_, s.count) = r;
  ++s.count;
}

std::vector<TelemetryRecord> FaultWindowRecorder::records() const {
  std::vector<TelemetryRecord> out;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const Slot& s = slots_[k];
    if (!s.captured) continue;
    for (std::uint64_t i = s.protect_from; i < s.count; ++i) out.push_back(at(k, i));
  }
  return out;
}

std::vector<std::pair<double, double>> FaultWindowRecorder::windows() const {
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const Slot& s = slots_[k];
    if (!s.captured || s.count == s.protect_from) continue;
    const double t0 = at(k, s.protect_from).t_s;
    const double t1 = at(k, s.count - 1).t_s;
    if (s.continues_previous && !out.empty()) {
      out.back().second = t1;
    } else {
      out.emplace_back(t0, t1);
    }
  }
  return out;
}

}  // namespace llrr::firmware
