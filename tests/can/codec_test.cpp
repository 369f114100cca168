// Every frame type round-trips, and encodes to the bytes PROTOCOL.md specifies (expected
// bytes below are worked out by hand from the frame tables, not taken from the codec).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hal/can_protocol/drive_protocol.h"
#include "hal/can_protocol/emcy_codes.h"

namespace llrr::hal {
namespace {

std::vector<int> bytes(const CanFrame& f) { return std::vector<int>(f.data, f.data + f.len); }

class Codec : public ::testing::Test {
 protected:
  DriveProtocol p{CanConfig{}};
};

TEST_F(Codec, CommandBytesFollowTheTable) {
  Command c;
  c.joints[0] = {1.0f, true};
  c.joints[1] = {-1.0f, false};
  c.joints[2] = {0.5f, true};  // 16383.5 rounds to even: 16384 = 0x4000
  CanFrame f;
  ASSERT_EQ(p.encode_command(c, 0x2A, f), EncodeResult::kOk);
  EXPECT_EQ(f.id, 0x200u);
  EXPECT_EQ(bytes(f), (std::vector<int>{0xFF, 0x7F, 0x01, 0x80, 0x00, 0x40, 0x05, 0x2A}));
}

TEST_F(Codec, CommandRoundTripsWithinHalfAStep) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> duty(-1.0f, 1.0f);
  for (int i = 0; i < 10000; ++i) {
    Command c;
    for (auto& j : c.joints) j = {duty(rng), (rng() & 1) != 0};
    const auto seq = static_cast<std::uint8_t>(i);
    CanFrame f;
    ASSERT_EQ(p.encode_command(c, seq, f), EncodeResult::kOk);
    CommandMessage m;
    ASSERT_EQ(p.decode_command(f, m), DecodeResult::kOk);
    EXPECT_EQ(m.sequence, seq);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_NEAR(m.command.joints[j].duty, c.joints[j].duty, 0.5 / 32767 + 1e-7);
      EXPECT_EQ(m.command.joints[j].enable, c.joints[j].enable);
    }
    // Decoding is exact and canonical: re-encoding gives the same bytes.
    CanFrame again;
    ASSERT_EQ(p.encode_command(m.command, m.sequence, again), EncodeResult::kOk);
    EXPECT_EQ(bytes(again), bytes(f));
  }
}

TEST_F(Codec, CommandRejectsNonFiniteAndOutOfRangeDutyAndWritesNothing) {
  for (float bad : {std::nanf(""), std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                    1.0001f, -1.0001f, 2.0f}) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      Command c;
      c.joints[j].duty = bad;
      CanFrame f;
      f.id = 0x123;
      f.len = 3;
      EXPECT_EQ(p.encode_command(c, 0, f), EncodeResult::kOutOfRange) << bad;
      EXPECT_EQ(f.id, 0x123u);
      EXPECT_EQ(f.len, 3);
    }
  }
}

TEST_F(Codec, FeedbackBytesFollowTheTable) {
  FeedbackMessage m;
  m.joint = Joint::kKnee;
  m.encoder_counts = -2;
  m.current_A = -1.234f;  // -1234 mA = 0xFB2E
  m.status = status::kReady | status::kEnabled | status::kFault;
  m.faults = drive_fault::kOvercurrent | drive_fault::kEncoder;
  m.sequence = 0xFE;
  CanFrame f;
  ASSERT_EQ(p.encode_feedback(m, f), EncodeResult::kOk);
  EXPECT_EQ(f.id, 0x182u);
  EXPECT_EQ(bytes(f), (std::vector<int>{0xFE, 0xFF, 0xFF, 0x2E, 0xFB, 0x07, 0x11, 0xFE}));
}

TEST_F(Codec, FeedbackRoundTrips) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> amps(-32.767f, 32.767f);
  std::uniform_int_distribution<std::int32_t> counts(-(1 << 23), (1 << 23) - 1);
  for (int i = 0; i < 10000; ++i) {
    FeedbackMessage m;
    m.joint = static_cast<Joint>(i % 3);
    m.encoder_counts = counts(rng);
    m.current_A = amps(rng);
    m.faults = static_cast<std::uint16_t>(rng() & kAllDriveFaults);
    m.status = static_cast<std::uint16_t>((rng() & 3u) | (m.faults ? status::kFault : 0u));
    m.sequence = static_cast<std::uint8_t>(rng());
    CanFrame f;
    ASSERT_EQ(p.encode_feedback(m, f), EncodeResult::kOk);
    FeedbackMessage d;
    ASSERT_EQ(p.decode_feedback(f, d), DecodeResult::kOk);
    EXPECT_EQ(d.joint, m.joint);
    EXPECT_EQ(d.encoder_counts, m.encoder_counts);  // within 24 bits: exact
    EXPECT_NEAR(d.current_A, m.current_A, 0.0005 + 1e-6);
    EXPECT_EQ(d.status, m.status);
    EXPECT_EQ(d.faults, m.faults);
    EXPECT_EQ(d.sequence, m.sequence);
  }
}

TEST_F(Codec, FeedbackCarriesTheLow24BitsOfTheCount) {
  FeedbackMessage m;
  m.encoder_counts = 0x01234567;
  CanFrame f;
  ASSERT_EQ(p.encode_feedback(m, f), EncodeResult::kOk);
  EXPECT_EQ(bytes(f)[0], 0x67);
  EXPECT_EQ(bytes(f)[1], 0x45);
  EXPECT_EQ(bytes(f)[2], 0x23);
  FeedbackMessage d;
  ASSERT_EQ(p.decode_feedback(f, d), DecodeResult::kOk);
  EXPECT_EQ(d.encoder_counts, 0x234567);
  m.encoder_counts = 0x00800000;  // bit 23 set: negative on the wire
  ASSERT_EQ(p.encode_feedback(m, f), EncodeResult::kOk);
  ASSERT_EQ(p.decode_feedback(f, d), DecodeResult::kOk);
  EXPECT_EQ(d.encoder_counts, -8388608);
}

TEST_F(Codec, FeedbackEncodeRejectsWhatDecodeWouldReject) {
  FeedbackMessage m;
  CanFrame f;
  m.current_A = 32.768f;
  EXPECT_EQ(p.encode_feedback(m, f), EncodeResult::kOutOfRange);
  m.current_A = std::nanf("");
  EXPECT_EQ(p.encode_feedback(m, f), EncodeResult::kOutOfRange);
  m.current_A = 0;
  m.faults = drive_fault::kEncoder;  // without status::kFault
  EXPECT_EQ(p.encode_feedback(m, f), EncodeResult::kOutOfRange);
  m.faults = 0x80;
  m.status = status::kFault;
  EXPECT_EQ(p.encode_feedback(m, f), EncodeResult::kOutOfRange);
}

TEST_F(Codec, EmcyBytesFollowCia301Layout) {
  EmcyMessage e;
  e.joint = Joint::kAnkle;
  e.error_code = emcy_code_for(drive_fault::kOvercurrent);
  e.faults = drive_fault::kOvercurrent;
  e.error_register = error_register_for(e.faults);
  CanFrame f;
  ASSERT_EQ(p.encode_emcy(e, f), EncodeResult::kOk);
  EXPECT_EQ(f.id, 0x083u);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x10, 0x23, 0x03, 0x02, 0x01, 0x00, 0x00, 0x00}));
  EmcyMessage d;
  ASSERT_EQ(p.decode_emcy(f, d), DecodeResult::kOk);
  EXPECT_EQ(d.joint, Joint::kAnkle);
  EXPECT_EQ(d.error_code, 0x2310);
  EXPECT_EQ(d.error_register, 0x03);
  EXPECT_EQ(d.faults, drive_fault::kOvercurrent);
}

TEST_F(Codec, EmcyRoundTripsForEveryFaultAndTheReset) {
  for (int bit = -1; bit < 7; ++bit) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EmcyMessage e;
      e.joint = static_cast<Joint>(j);
      e.faults = bit < 0 ? 0 : static_cast<std::uint16_t>(1u << bit);
      e.error_code = bit < 0 ? emcy_code::kErrorReset : emcy_code_for(e.faults);
      e.error_register = error_register_for(e.faults);
      CanFrame f;
      ASSERT_EQ(p.encode_emcy(e, f), EncodeResult::kOk) << bit;
      EmcyMessage d;
      ASSERT_EQ(p.decode_emcy(f, d), DecodeResult::kOk) << bit;
      EXPECT_EQ(d.error_code, e.error_code);
      EXPECT_EQ(d.error_register, e.error_register);
      EXPECT_EQ(d.faults, e.faults);
      EXPECT_EQ(d.joint, e.joint);
    }
  }
}

TEST(EmcyCodes, EachFaultHasItsCia301Code) {
  EXPECT_EQ(emcy_code_for(drive_fault::kOvercurrent), 0x2310);
  EXPECT_EQ(emcy_code_for(drive_fault::kOvervoltage), 0x3210);
  EXPECT_EQ(emcy_code_for(drive_fault::kUndervoltage), 0x3220);
  EXPECT_EQ(emcy_code_for(drive_fault::kOvertemperature), 0x4210);
  EXPECT_EQ(emcy_code_for(drive_fault::kEncoder), 0x7305);
  EXPECT_EQ(emcy_code_for(drive_fault::kCommandTimeout), 0x8250);
  EXPECT_EQ(emcy_code_for(drive_fault::kInternal), 0x6100);
  EXPECT_EQ(error_register_for(0), 0);
  EXPECT_EQ(error_register_for(drive_fault::kOvercurrent), 0x03);
  EXPECT_EQ(error_register_for(drive_fault::kUndervoltage), 0x05);
  EXPECT_EQ(error_register_for(drive_fault::kOvertemperature), 0x09);
  EXPECT_EQ(error_register_for(drive_fault::kCommandTimeout), 0x11);
  EXPECT_EQ(error_register_for(drive_fault::kEncoder), 0x81);
}

TEST_F(Codec, HeartbeatNmtAndSyncRoundTrip) {
  for (NmtState s : {NmtState::kBootUp, NmtState::kStopped, NmtState::kOperational, NmtState::kPreOperational}) {
    CanFrame f;
    ASSERT_EQ(p.encode_heartbeat({Joint::kKnee, s}, f), EncodeResult::kOk);
    EXPECT_EQ(f.id, 0x702u);
    EXPECT_EQ(bytes(f), std::vector<int>{static_cast<int>(s)});
    HeartbeatMessage h;
    ASSERT_EQ(p.decode_heartbeat(f, h), DecodeResult::kOk);
    EXPECT_EQ(h.state, s);
    EXPECT_EQ(h.joint, Joint::kKnee);
  }
  for (NmtCommand c : {NmtCommand::kStart, NmtCommand::kStop, NmtCommand::kEnterPreOperational,
                       NmtCommand::kResetNode, NmtCommand::kResetCommunication}) {
    CanFrame f;
    ASSERT_EQ(p.encode_nmt({c, 3}, f), EncodeResult::kOk);
    EXPECT_EQ(f.id, 0x000u);
    EXPECT_EQ(bytes(f), (std::vector<int>{static_cast<int>(c), 3}));
    NmtMessage n;
    ASSERT_EQ(p.decode_nmt(f, n), DecodeResult::kOk);
    EXPECT_EQ(n.command, c);
    EXPECT_EQ(n.node_id, 3);
  }
  CanConfig with_sync;
  with_sync.sync_enabled = true;
  const DriveProtocol ps(with_sync);
  CanFrame f;
  ASSERT_EQ(ps.encode_sync(f), EncodeResult::kOk);
  EXPECT_EQ(f.id, 0x080u);
  EXPECT_EQ(f.len, 0);
  EXPECT_EQ(ps.decode_sync(f), DecodeResult::kOk);
  // Without SYNC enabled, 0x080 is nobody's id.
  EXPECT_EQ(p.decode_sync(f), DecodeResult::kUnknownId);
}

TEST(CodecConfig, OverriddenIdsAreUsedAndOthersFollowTheNodeId) {
  CanConfig c;
  c.command_id = 0x210;
  c.drives[1] = default_drive_bus(9);
  c.drives[2].feedback_id = 0x1A0;
  ASSERT_EQ(check_can_ids(c), nullptr);
  const DriveProtocol p(c);
  FrameType t;
  ASSERT_TRUE(p.classify(0x189, t));
  EXPECT_EQ(t.kind, FrameKind::kFeedback);
  EXPECT_EQ(t.joint, Joint::kKnee);
  ASSERT_TRUE(p.classify(0x1A0, t));
  EXPECT_EQ(t.joint, Joint::kAnkle);
  EXPECT_FALSE(p.classify(0x183, t));
  EXPECT_FALSE(p.classify(0x200, t));
  ASSERT_TRUE(p.classify(0x210, t));
  EXPECT_EQ(t.kind, FrameKind::kCommand);
  CanFrame f;
  ASSERT_EQ(p.encode_heartbeat({Joint::kKnee, NmtState::kOperational}, f), EncodeResult::kOk);
  EXPECT_EQ(f.id, 0x709u);
}

}  // namespace
}  // namespace llrr::hal
