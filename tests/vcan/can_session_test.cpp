// A firmware session on the SocketCAN bench (boards/vcan-bench/board.yaml, vcan0, the drive
// emulator in a thread) leaves its bus in the session record: summary.json's `can` block and
// the console's `can:` lines, with counts that agree with what the drives saw.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "firmware/app/session.h"
#include "firmware/app/session_report.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

TEST(CanSession, SummaryCarriesTheBusAsTheDrivesSawIt) {
  bench::EmulatorThread emu(bench::bench_emulator_config());
  firmware::SessionOptions o;
  o.board_path = bench::kBenchBoard;
  o.exercise = "cpm-knee";
  o.controller = "computed-torque";
  o.duration_s = 0.5;
  o.plots = false;
  o.keep_telemetry = false;
  const firmware::SessionResult r = firmware::run_session(o);
  emu.stop();
  ASSERT_EQ(r.end, firmware::SessionEnd::kCompleted) << r.reason;
  ASSERT_TRUE(r.can.has_value()) << "a socketcan session reports its bus";
  const hal::CanBusReport& c = *r.can;
  const std::uint64_t commands = emu.drives().commands().size();
  ASSERT_GT(commands, 400u);
  // Every COMMAND the drives received was one the backend sent; besides those only the three
  // NMT frames (reset communication, start, stop) and the start-up's 12 SDO requests (1018h
  // sub 1..4 of each drive) went out.
  EXPECT_EQ(c.tx_frames, commands + 15);
  EXPECT_EQ(emu.drives().stats().sdo_requests, 12u);
  EXPECT_EQ(c.tx_drops, 0u);
  EXPECT_EQ(c.tx_errors, 0u);
  EXPECT_EQ(c.error_frames, 0u);
  EXPECT_EQ(c.bus_state, hal::CanBusState::kActive);
  EXPECT_EQ(c.bus_state_changes, 0u);
  // Each round trip counted is a command all three drives answered: three accepted frames.
  EXPECT_GT(c.round_trips, commands / 2);
  EXPECT_LE(c.round_trips, commands);
  EXPECT_GE(c.decode[0], 3 * c.round_trips);
  EXPECT_GT(c.round_trip_p50_us, 0.0);
  EXPECT_LE(c.round_trip_p50_us, c.round_trip_p99_us);
  EXPECT_LE(c.round_trip_p99_us, c.round_trip_max_us + 10.0) << "p99 is a 10 us bin's upper edge";
  for (std::size_t i = 1; i < c.decode.size(); ++i) EXPECT_EQ(c.decode[i], 0u) << "decode result " << i;

  const nlohmann::json j = nlohmann::json::parse(firmware::summary_json(r));
  ASSERT_TRUE(j["can"].is_object());
  EXPECT_EQ(j["can"]["tx_frames"], c.tx_frames);
  EXPECT_EQ(j["can"]["round_trip"]["count"], c.round_trips);
  EXPECT_EQ(j["can"]["bus_state"], "error-active");
  const std::string console = firmware::format_session_report(r);
  EXPECT_NE(console.find("can: bus error-active"), std::string::npos) << console;
  // The identity each drive's SDO server gave, as llrr-drive-emu defines it.
  ASSERT_TRUE(j["drives"].is_array());
  ASSERT_EQ(j["drives"].size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& d = j["drives"][k];
    EXPECT_EQ(d["joint"], hal::kJointNames[k]);
    EXPECT_EQ(d["node_id"], k + 1);
    EXPECT_EQ(d["vendor_id"], tools::EmulatedDrives::kVendorId);
    EXPECT_EQ(d["product_code"], tools::EmulatedDrives::kProductCode);
    EXPECT_EQ(d["revision"], tools::EmulatedDrives::kRevision);
    EXPECT_EQ(d["serial"], tools::EmulatedDrives::kSerialBase + k + 1);
  }
  EXPECT_NE(console.find("drive knee: node 2, vendor 0x4C4C5252, product 0x00000001, revision 0x00010000, serial 1002"),
            std::string::npos)
      << console;
  ASSERT_TRUE(j["can"]["shutdown"].is_object());
  EXPECT_EQ(j["can"]["shutdown"]["unconfirmed"].size(), 0u);
  EXPECT_EQ(j["can"]["shutdown"]["nmt_stop_sent"], true);
  std::printf("MEASURED session can block: tx %llu, accepted %llu, round trips %llu p50 %.0f us p99 %.0f us max %.0f us\n",
              static_cast<unsigned long long>(c.tx_frames), static_cast<unsigned long long>(c.decode[0]),
              static_cast<unsigned long long>(c.round_trips), c.round_trip_p50_us, c.round_trip_p99_us,
              c.round_trip_max_us);
}

}  // namespace
}  // namespace llrr
