// The SocketCAN backend's per-class bus rules that need no kernel: error frames classified
// from crafted struct can_frame exactly as linux/can/error.h lays them out, arrival times
// moved onto the loop's clock, CAN FD frames rejected by the codec, and summary.json's
// `can` block (null for a backend without a bus).
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>

#include <nlohmann/json.hpp>

#include "firmware/app/session_report.h"
#include "hal/can_protocol/drive_protocol.h"
#include "hal/socketcan/can_socket.h"
#include "hal/socketcan/feedback_tracker.h"
#include "hal/socketcan/frame_convert.h"

namespace llrr {
namespace {

can_frame error_frame(canid_t classes) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  return f;
}

TEST(CanErrorClass, LostArbitrationIsOnlyLostArbitration) {
  can_frame f = error_frame(CAN_ERR_LOSTARB);
  f.data[0] = 5;  // the bit where arbitration was lost
  const hal::CanErrorInfo e = hal::classify_error_frame(f);
  EXPECT_TRUE(e.lost_arbitration);
  EXPECT_FALSE(e.bus_off || e.no_ack || e.warning || e.passive || e.protocol || e.controller_other ||
               e.bus_error_only || e.transceiver || e.tx_timeout || e.restarted);
}

TEST(CanErrorClass, ControllerStateBitsGiveWarningPassiveAndActive) {
  can_frame f = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT);
  f.data[1] = CAN_ERR_CRTL_TX_WARNING;
  f.data[6] = 97;  // TEC
  f.data[7] = 3;   // REC
  hal::CanErrorInfo e = hal::classify_error_frame(f);
  EXPECT_TRUE(e.warning);
  EXPECT_FALSE(e.passive);
  EXPECT_FALSE(e.controller_other);
  ASSERT_TRUE(e.has_counters);
  EXPECT_EQ(e.tx_error_count, 97);
  EXPECT_EQ(e.rx_error_count, 3);

  f.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  e = hal::classify_error_frame(f);
  EXPECT_TRUE(e.passive);
  EXPECT_FALSE(e.warning);

  f.data[1] = CAN_ERR_CRTL_ACTIVE;
  e = hal::classify_error_frame(f);
  EXPECT_TRUE(e.back_to_active);
  EXPECT_FALSE(e.warning || e.passive || e.controller_other);

  f.data[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  f.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;  // no counters this time
  e = hal::classify_error_frame(f);
  EXPECT_TRUE(e.controller_other);
  EXPECT_FALSE(e.has_counters) << "data[6..7] are counters only with CAN_ERR_CNT";
}

TEST(CanErrorClass, BusOffNoAckAndCombinedClasses) {
  EXPECT_TRUE(hal::classify_error_frame(error_frame(CAN_ERR_BUSOFF)).bus_off);
  const hal::CanErrorInfo ack = hal::classify_error_frame(error_frame(CAN_ERR_ACK | CAN_ERR_BUSERROR));
  EXPECT_TRUE(ack.no_ack);
  EXPECT_FALSE(ack.bus_error_only) << "the bus-error bit with a class is that class";
  EXPECT_TRUE(hal::classify_error_frame(error_frame(CAN_ERR_BUSERROR)).bus_error_only);
  const hal::CanErrorInfo both = hal::classify_error_frame(error_frame(CAN_ERR_PROT | CAN_ERR_RESTARTED));
  EXPECT_TRUE(both.protocol);
  EXPECT_TRUE(both.restarted);
  EXPECT_FALSE(both.bus_off);
  EXPECT_TRUE(hal::classify_error_frame(error_frame(CAN_ERR_TRX)).transceiver);
  EXPECT_TRUE(hal::classify_error_frame(error_frame(CAN_ERR_TX_TIMEOUT)).tx_timeout);
}

TEST(CanArrivalTime, FreshSampleCarriesItsFramesArrivalOnTheLoopsClock) {
  hal::FeedbackTracker t(3, 0);
  t.command_sent(7);
  const hal::TimeNs rx_clock_now = 1'700'000'000'000'000'000;  // CLOCK_REALTIME at the read
  const hal::TimeNs now = 5'000'000;                            // the loop's clock at the read
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    hal::FeedbackMessage m;
    m.joint = static_cast<hal::Joint>(j);
    m.status = hal::status::kReady;
    m.sequence = 7;
    // Arrived 300 us, 200 us, 0 us before the read; the last stamped "after" it (a clock step).
    const hal::TimeNs ages[] = {300'000, 200'000, -50'000};
    t.on_feedback(m, rx_clock_now - ages[j]);
  }
  hal::Feedback out;
  ASSERT_EQ(t.close_read(now, out, rx_clock_now), 3);
  EXPECT_EQ(out.joints[0].sample_time_ns, now - 300'000);
  EXPECT_EQ(out.joints[1].sample_time_ns, now - 200'000);
  EXPECT_EQ(out.joints[2].sample_time_ns, now) << "never later than the read";
  // Not fresh at the next read: the sample keeps its own time, so its age keeps growing.
  ASSERT_EQ(t.close_read(now + 1'000'000, out, rx_clock_now + 1'000'000), 0);
  EXPECT_EQ(out.joints[0].sample_time_ns, now - 300'000);
}

TEST(CanFormats, FdExtendedAndRemoteFramesAreUnsupported) {
  const hal::DriveProtocol p{hal::CanConfig{}};
  hal::FeedbackMessage m;
  m.status = hal::status::kReady;
  hal::CanFrame f;
  ASSERT_EQ(p.encode_feedback(m, f), hal::EncodeResult::kOk);
  hal::DecodedFrame d;
  hal::DecodeStats stats;
  ASSERT_EQ(p.decode(f, d, stats), hal::DecodeResult::kOk);
  hal::RawCanFrame raw = hal::to_raw_frame(f);
  raw.fd = true;
  EXPECT_EQ(p.decode(hal::to_can_frame(raw), d, stats), hal::DecodeResult::kUnsupported)
      << "an FD frame on a feedback id, same bytes";
  hal::CanFrame ext = f;
  ext.extended = true;
  EXPECT_EQ(p.decode(ext, d, stats), hal::DecodeResult::kUnsupported);
  hal::CanFrame rtr = f;
  rtr.remote = true;
  EXPECT_EQ(p.decode(rtr, d, stats), hal::DecodeResult::kUnsupported);
  EXPECT_EQ(stats.of(hal::DecodeResult::kUnsupported), 3u);
}

TEST(CanSummary, CanBlockIsNullWithoutABusAndNamesEveryCounterWithOne) {
  firmware::SessionResult r;
  nlohmann::json j = nlohmann::json::parse(firmware::summary_json(r));
  ASSERT_TRUE(j.contains("can"));
  EXPECT_TRUE(j["can"].is_null());

  hal::CanBusReport c;
  c.decode[0] = 1000;
  c.decode[static_cast<std::size_t>(hal::DecodeResult::kBadLength)] = 2;
  c.decode[static_cast<std::size_t>(hal::DecodeResult::kUnsupported)] = 3;
  c.rx_extended = 1;
  c.rx_remote = 1;
  c.rx_fd = 1;
  c.error_frames = 4;
  c.err_lost_arbitration = 1;
  c.err_passive = 1;
  c.err_bus_off = 1;
  c.err_no_ack = 1;
  c.bus_state = hal::CanBusState::kPassive;
  c.worst_bus_state = hal::CanBusState::kBusOff;
  c.bus_state_changes = 3;
  c.tx_drops = 17;
  c.rx_overflows = 5;
  c.round_trips = 900;
  c.round_trip_p50_us = 480;
  c.round_trip_p99_us = 1010;
  c.round_trip_max_us = 4000;
  r.can = c;
  j = nlohmann::json::parse(firmware::summary_json(r));
  const auto& b = j["can"];
  EXPECT_EQ(b["decode_accepted"], 1000);
  EXPECT_EQ(b["decode_rejected"]["bad_length"], 2);
  EXPECT_EQ(b["decode_rejected"]["unsupported"], 3);
  EXPECT_EQ(b["decode_rejected"]["unknown_id"], 0);
  EXPECT_EQ(b["rx_formats"]["fd"], 1);
  EXPECT_EQ(b["error_frames"]["total"], 4);
  EXPECT_EQ(b["error_frames"]["lost_arbitration"], 1);
  EXPECT_EQ(b["error_frames"]["error_passive"], 1);
  EXPECT_EQ(b["error_frames"]["bus_off"], 1);
  EXPECT_EQ(b["error_frames"]["no_ack"], 1);
  EXPECT_EQ(b["bus_state"], "error-passive");
  EXPECT_EQ(b["worst_bus_state"], "bus-off");
  EXPECT_EQ(b["bus_state_changes"], 3);
  EXPECT_EQ(b["tx_drops"], 17);
  EXPECT_EQ(b["tx_retries"], 0);
  EXPECT_EQ(b["rx_overflows"], 5);
  EXPECT_EQ(b["round_trip"]["p99_us"], 1010.0);
  const std::string console = firmware::format_session_report(r);
  EXPECT_NE(console.find("can: bus error-passive (worst bus-off, 3 changes)"), std::string::npos) << console;
  EXPECT_NE(console.find("17 dropped"), std::string::npos) << console;
}

}  // namespace
}  // namespace llrr
