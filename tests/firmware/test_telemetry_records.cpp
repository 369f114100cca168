// The telemetry writer keeps its records: rows formatted exactly as printf would, the seconds
// around every fault kept whatever the ring drops, virtual time waiting instead of dropping,
// and every loss counted with its time.
#include <gtest/gtest.h>

#include <limits>
#include <sched.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "firmware/telemetry/fault_window.h"
#include "firmware/telemetry/telemetry_csv.h"
#include "firmware/telemetry/telemetry_writer.h"

namespace llrr::firmware {
namespace {

// The row as the writer formatted it before: one fprintf per value.
std::string printf_row(const TelemetryRecord& r) {
  std::string s;
  char b[64];
  auto add = [&s, &b](int n) { s.append(b, static_cast<std::size_t>(n)); };
  add(std::snprintf(b, sizeof b, "%.6f,%u,%d,%u", r.t_s, unsigned{r.state}, r.overrun ? 1 : 0, r.compute_ns));
  for (double v : r.q_ref_rad) add(std::snprintf(b, sizeof b, ",%.7g", v));
  for (double v : r.qd_ref_rad_s) add(std::snprintf(b, sizeof b, ",%.7g", v));
  for (double v : r.q_rad) add(std::snprintf(b, sizeof b, ",%.7g", v));
  for (double v : r.qd_rad_s) add(std::snprintf(b, sizeof b, ",%.7g", v));
  for (float v : r.current_A) add(std::snprintf(b, sizeof b, ",%.5g", static_cast<double>(v)));
  for (double v : r.voltage_V) add(std::snprintf(b, sizeof b, ",%.5g", v));
  for (float v : r.duty) add(std::snprintf(b, sizeof b, ",%.5g", static_cast<double>(v)));
  for (auto v : r.drive_status) add(std::snprintf(b, sizeof b, ",%u", unsigned{v}));
  for (auto v : r.drive_faults) add(std::snprintf(b, sizeof b, ",%u", unsigned{v}));
  add(std::snprintf(b, sizeof b, ",%u", r.fault_bits));
  for (double v : r.q_joint_rad) add(std::snprintf(b, sizeof b, ",%.7g", v));
  s += '\n';
  return s;
}

TEST(TelemetryCsvRow, IsWhatPrintfWrites) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  auto value = [&] { return mantissa(rng) * std::pow(10.0, exponent(rng)); };
  for (int k = 0; k < 2000; ++k) {
    TelemetryRecord r;
    r.t_s = k == 0 ? 0.0 : std::abs(value()) * 1e-3;
    r.state = static_cast<std::uint8_t>(k % 5);
    r.overrun = k % 3 == 0;
    r.compute_ns = static_cast<std::uint32_t>(rng());
    for (std::size_t j = 0; j < 3; ++j) {
      r.q_ref_rad[j] = value();
      r.qd_ref_rad_s[j] = k == 1 ? -0.0 : value();
      r.q_rad[j] = value();
      r.qd_rad_s[j] = value();
      r.current_A[j] = static_cast<float>(value());
      r.voltage_V[j] = value();
      r.duty[j] = static_cast<float>(value());
      r.drive_status[j] = static_cast<std::uint16_t>(rng());
      r.drive_faults[j] = static_cast<std::uint16_t>(rng());
      // No joint sensor (NaN) in some records: the CSV prints nan, as printf does.
      r.q_joint_rad[j] = k % 7 == 0 ? std::numeric_limits<double>::quiet_NaN() : value();
    }
    r.fault_bits = static_cast<std::uint32_t>(rng());
    char row[kTelemetryCsvRowMaxChars];
    const std::size_t n = format_telemetry_csv_row(row, r);
    ASSERT_EQ(std::string(row, n), printf_row(r)) << "record " << k;
  }
}

TelemetryRecord at_ms(int k) {
  TelemetryRecord r;
  r.t_s = 1e-3 * k;
  r.compute_ns = static_cast<std::uint32_t>(k);  // identifies the record
  return r;
}

std::vector<int> ids(const std::vector<TelemetryRecord>& v) {
  std::vector<int> out;
  for (const auto& r : v) out.push_back(static_cast<int>(r.compute_ns));
  return out;
}

std::vector<int> range(int first, int last) {
  std::vector<int> out;
  for (int k = first; k <= last; ++k) out.push_back(k);
  return out;
}

TEST(FaultWindow, KeepsTheRecordsBeforeAndAfterAFault) {
  FaultWindowRecorder w({100, 50, 2});
  for (int k = 0; k < 3000; ++k) {
    TelemetryRecord r = at_ms(k);
    if (k >= 1000) r.fault_bits = 1u << 3;  // latched from k = 1000 on
    w.record(r);
  }
  EXPECT_EQ(w.faults(), 1u);
  EXPECT_EQ(ids(w.records()), range(901, 1050));  // 99 before + the fault's record + 50 after
  ASSERT_EQ(w.windows().size(), 1u);
  EXPECT_DOUBLE_EQ(w.windows()[0].first, 0.901);
  EXPECT_DOUBLE_EQ(w.windows()[0].second, 1.050);
  EXPECT_EQ(w.lost(), 0u);
}

TEST(FaultWindow, AFaultDuringTheCaptureExtendsItAcrossSlots) {
  FaultWindowRecorder w({10, 10, 3});  // slots of 20 records
  for (int k = 0; k < 200; ++k) {
    TelemetryRecord r = at_ms(k);
    if (k >= 50) r.drive_faults[1] = 0x1;
    if (k >= 55) r.drive_faults[1] = 0x3;  // a second drive fault bit: a new fault
    if (k >= 62) r.state = 4;              // FAULT entered
    w.record(r);
  }
  EXPECT_EQ(w.faults(), 3u);
  // 41..50 before the first, then 10 after the last (62): 41..72, 32 records over two slots.
  EXPECT_EQ(ids(w.records()), range(41, 72));
  ASSERT_EQ(w.windows().size(), 1u);
  EXPECT_DOUBLE_EQ(w.windows()[0].first, 0.041);
  EXPECT_DOUBLE_EQ(w.windows()[0].second, 0.072);
}

TEST(FaultWindow, LaterFaultsGetTheirOwnWindowsUntilTheSlotsRunOut) {
  FaultWindowRecorder w({5, 5, 2});
  std::uint32_t bits = 0;
  for (int k = 0; k < 400; ++k) {
    if (k == 100 || k == 200 || k == 300) bits = bits * 2 + 1;  // a new bit each time
    TelemetryRecord r = at_ms(k);
    r.fault_bits = bits;
    w.record(r);
  }
  EXPECT_EQ(w.faults(), 3u);
  std::vector<int> expected = range(96, 105);
  for (int k : range(196, 205)) expected.push_back(k);
  EXPECT_EQ(ids(w.records()), expected);
  EXPECT_EQ(w.windows().size(), 2u);
  EXPECT_EQ(w.lost(), 6u);  // the third fault's record and the five after it
}

TEST(FaultWindow, AFaultAtTheStartKeepsWhatThereIs) {
  FaultWindowRecorder w({100, 3, 1});
  for (int k = 0; k < 10; ++k) {
    TelemetryRecord r = at_ms(k);
    r.fault_bits = k >= 2 ? 1u : 0u;
    w.record(r);
  }
  EXPECT_EQ(ids(w.records()), range(0, 5));
}

TEST(TelemetryWriter, VirtualTimeWaitsForTheWriterInsteadOfDropping) {
  TelemetryOptions o;
  o.ring_capacity = 2;
  o.keep_in_memory = true;
  o.wait_when_full = true;
  o.expected_records = 5000;
  TelemetryWriter w(o);
  w.start();
  for (int k = 0; k < 5000; ++k) ASSERT_TRUE(w.push(at_ms(k)));
  w.stop();
  EXPECT_EQ(w.dropped(), 0u);
  EXPECT_EQ(w.written(), 5000u);
  EXPECT_EQ(ids(w.records()), range(0, 4999));
  EXPECT_TRUE(w.dropped_intervals().empty());
}

// The writer keeps off the loop's CPU wherever the process may use another one.
TEST(TelemetryWriter, KeepsOffTheLoopsCpu) {
  cpu_set_t mine;
  CPU_ZERO(&mine);
  ASSERT_EQ(sched_getaffinity(0, sizeof(mine), &mine), 0);
  int loop_cpu = -1;
  for (int c = 0; c < CPU_SETSIZE && loop_cpu < 0; ++c) {
    if (CPU_ISSET(c, &mine)) loop_cpu = c;
  }
  ASSERT_GE(loop_cpu, 0);
  TelemetryOptions o;
  o.avoid_cpu = loop_cpu;
  TelemetryWriter w(o);
  EXPECT_EQ(w.start(), "");
  if (CPU_COUNT(&mine) > 1) {
    EXPECT_FALSE(w.writer_may_run_on(loop_cpu));
    for (int c = loop_cpu + 1; c < CPU_SETSIZE; ++c) {
      if (CPU_ISSET(c, &mine)) {
        EXPECT_TRUE(w.writer_may_run_on(c)) << "cpu " << c;
      }
    }
  } else {
    EXPECT_TRUE(w.writer_may_run_on(loop_cpu));  // one CPU: nowhere else to go
  }
  w.stop();
  // Without a loop CPU to avoid, it may run wherever the process may.
  TelemetryWriter free_writer(TelemetryOptions{});
  free_writer.start();
  EXPECT_TRUE(free_writer.writer_may_run_on(loop_cpu));
  free_writer.stop();
}

TEST(TelemetryWriter, RealTimeDropsCountsAndTimesWithoutWaiting) {
  TelemetryOptions o;
  o.ring_capacity = 4;
  o.keep_in_memory = true;
  o.fault_window = {10, 10, 1};
  TelemetryWriter w(o);
  w.set_paused(true);  // a stalled disk
  w.start();
  for (int k = 0; k < 1000; ++k) {
    TelemetryRecord r = at_ms(k);
    r.fault_bits = k >= 500 ? 1u : 0u;
    w.push(r);
  }
  w.set_paused(false);
  w.stop();
  EXPECT_EQ(w.written(), 4u);
  EXPECT_EQ(w.dropped(), 996u);
  ASSERT_EQ(w.dropped_intervals().size(), 1u);
  EXPECT_DOUBLE_EQ(w.dropped_intervals()[0].t_first_s, 0.004);
  EXPECT_DOUBLE_EQ(w.dropped_intervals()[0].t_last_s, 0.999);
  EXPECT_EQ(w.dropped_intervals()[0].records, 996u);
  EXPECT_EQ(ids(w.records()), range(0, 3));
  EXPECT_EQ(ids(w.fault_window().records()), range(491, 510));  // the fault survived the loss
}

TEST(TelemetryWriter, WaitingNeverOutlastsAPausedConsumer) {
  TelemetryOptions o;
  o.ring_capacity = 2;
  o.wait_when_full = true;
  TelemetryWriter w(o);
  w.set_paused(true);
  w.start();
  for (int k = 0; k < 100; ++k) w.push(at_ms(k));
  w.set_paused(false);
  w.stop();
  EXPECT_EQ(w.written(), 2u);
  EXPECT_EQ(w.dropped(), 98u);
}

TEST(TelemetryWriter, WritesTheCsvOnlyOnStop) {
  const auto dir = std::filesystem::temp_directory_path() / ("llrr_writer_csv_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  TelemetryOptions o;
  o.csv_path = (dir / "telemetry.csv").string();
  o.wait_when_full = true;
  TelemetryWriter w(o);
  w.start();
  std::string expected = telemetry_csv_header() + "\n";
  for (int k = 0; k < 5000; ++k) {
    w.push(at_ms(k));
    expected += printf_row(at_ms(k));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "telemetry.csv"));
  w.stop();
  EXPECT_FALSE(w.write_failed()) << w.write_error();
  std::ifstream in(dir / "telemetry.csv");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), expected);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}), 1);
}

}  // namespace
}  // namespace llrr::firmware
