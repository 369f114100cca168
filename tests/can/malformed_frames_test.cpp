// Every malformed frame is rejected with its reason and counted; none is ever trusted.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "hal/can_protocol/drive_protocol.h"

namespace llrr::hal {
namespace {

CanFrame make(std::uint32_t id, std::vector<int> data) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(data.size());
  for (std::size_t i = 0; i < data.size() && i < kCanMaxLen; ++i) f.data[i] = static_cast<std::uint8_t>(data[i]);
  return f;
}

// One valid frame of each kind for the default board (hand-built bytes).
std::vector<CanFrame> valid_frames() {
  return {make(0x000, {0x01, 0x00}),
          make(0x200, {0, 0, 0, 0, 0, 0, 0x07, 1}),
          make(0x181, {1, 2, 3, 4, 5, 0x03, 0x00, 9}),
          make(0x182, {1, 2, 3, 4, 5, 0x07, 0x40, 9}),
          make(0x183, {1, 2, 3, 4, 5, 0x18, 0x00, 9}),  // STO open, motor power present
          make(0x083, {0x10, 0x23, 0x03, 0x02, 0x01, 0, 0, 0}),
          make(0x701, {0x05}),
          make(0x282, {0x34, 0x52, 9})};
}

class Malformed : public ::testing::Test {
 protected:
  DriveProtocol p{CanConfig{}};
  DecodeStats stats;
  DecodeResult decode(const CanFrame& f) {
    DecodedFrame d;
    return p.decode(f, d, stats);
  }
};

TEST_F(Malformed, TheValidFramesAreValid) {
  for (const CanFrame& f : valid_frames()) EXPECT_EQ(decode(f), DecodeResult::kOk) << std::hex << f.id;
  EXPECT_EQ(stats.accepted(), 8u);
  EXPECT_EQ(stats.rejected(), 0u);
}

TEST_F(Malformed, EveryWrongLengthIsRejected) {
  std::uint64_t expected = 0;
  for (const CanFrame& good : valid_frames()) {
    for (int len = 0; len <= 255; ++len) {
      if (len == good.len) continue;
      CanFrame f = good;
      f.len = static_cast<std::uint8_t>(len);  // lengths above 8 must never be read past data[8]
      EXPECT_EQ(decode(f), DecodeResult::kBadLength) << std::hex << f.id << " len " << std::dec << len;
      ++expected;
    }
  }
  EXPECT_EQ(stats.of(DecodeResult::kBadLength), expected);
  EXPECT_EQ(stats.accepted(), 0u);
}

TEST_F(Malformed, EveryUnknownIdIsRejected) {
  const std::set<std::uint32_t> ours{0x000, 0x200, 0x181, 0x182, 0x183, 0x081, 0x082, 0x083,
                                     0x701, 0x702, 0x703, 0x281, 0x282, 0x283, 0x581, 0x582, 0x583,
                                     0x601, 0x602, 0x603};
  std::uint64_t unknown = 0;
  for (std::uint32_t id = 0; id <= 0x7FF; ++id) {
    const DecodeResult r = decode(make(id, {0, 0, 0, 0, 0, 0, 0, 0}));
    if (ours.count(id)) {
      EXPECT_NE(r, DecodeResult::kUnknownId) << std::hex << id;
    } else {
      EXPECT_EQ(r, DecodeResult::kUnknownId) << std::hex << id;
      ++unknown;
    }
  }
  EXPECT_EQ(unknown, 0x800u - ours.size());
  EXPECT_EQ(stats.of(DecodeResult::kUnknownId), unknown);
}

TEST_F(Malformed, ExtendedRemoteAndErrorFramesAreUnsupported) {
  for (const CanFrame& good : valid_frames()) {
    CanFrame f = good;
    f.extended = true;
    EXPECT_EQ(decode(f), DecodeResult::kUnsupported);
    f = good;
    f.remote = true;
    EXPECT_EQ(decode(f), DecodeResult::kUnsupported);
    f = good;
    f.error = true;
    EXPECT_EQ(decode(f), DecodeResult::kUnsupported);
  }
  EXPECT_EQ(stats.of(DecodeResult::kUnsupported), 3u * valid_frames().size());
}

TEST_F(Malformed, InvalidDutyAndCurrentAreOutOfRange) {
  for (int j = 0; j < 3; ++j) {
    CanFrame f = make(0x200, {0, 0, 0, 0, 0, 0, 0, 0});
    f.data[2 * j + 1] = 0x80;  // raw -32768
    EXPECT_EQ(decode(f), DecodeResult::kOutOfRange) << j;
    CanFrame ok = f;
    ok.data[2 * j] = 0x01;  // raw -32767 = duty -1: valid
    EXPECT_EQ(decode(ok), DecodeResult::kOk) << j;
  }
  for (std::uint32_t id : {0x181u, 0x182u, 0x183u}) {
    EXPECT_EQ(decode(make(id, {0, 0, 0, 0x00, 0x80, 0, 0, 0})), DecodeResult::kOutOfRange);
    EXPECT_EQ(decode(make(id, {0, 0, 0, 0x01, 0x80, 0, 0, 0})), DecodeResult::kOk);  // -32.767 A
  }
  EXPECT_EQ(stats.of(DecodeResult::kOutOfRange), 6u);
  EXPECT_EQ(stats.accepted(), 6u);
}

TEST_F(Malformed, ReservedBitsAreRejected) {
  int n = 0;
  for (int bit = 3; bit < 8; ++bit) {
    EXPECT_EQ(decode(make(0x200, {0, 0, 0, 0, 0, 0, 1 << bit, 0})), DecodeResult::kReservedBits);
    ++n;
  }
  // Status bits 3 (STO) and 4 (motor power) are signals; 5..7 stay reserved.
  for (int bit = 5; bit < 8; ++bit) {
    EXPECT_EQ(decode(make(0x181, {0, 0, 0, 0, 0, 1 << bit, 0, 0})), DecodeResult::kReservedBits);
    EXPECT_EQ(decode(make(0x181, {0, 0, 0, 0, 0, 0x18 | (1 << bit), 0, 0})), DecodeResult::kReservedBits);
    n += 2;
  }
  // Joint sensor: bit 15 is reserved, whatever the angle and the ok bit.
  for (int hi : {0x80, 0xBF, 0xC0, 0xFF}) {
    EXPECT_EQ(decode(make(0x283, {0x00, hi, 3})), DecodeResult::kReservedBits) << hi;
    ++n;
  }
  EXPECT_EQ(decode(make(0x181, {0, 0, 0, 0, 0, 0x04, 0x80, 0})), DecodeResult::kReservedBits);
  EXPECT_EQ(decode(make(0x081, {0x10, 0x23, 0x03, 0x00, 0x81, 0, 0, 0})), DecodeResult::kReservedBits);
  n += 2;
  for (int byte = 5; byte < 8; ++byte) {
    CanFrame f = make(0x081, {0x10, 0x23, 0x03, 0x00, 0x01, 0, 0, 0});
    f.data[byte] = 0x01;
    EXPECT_EQ(decode(f), DecodeResult::kReservedBits) << byte;
    ++n;
  }
  EXPECT_EQ(stats.of(DecodeResult::kReservedBits), static_cast<std::uint64_t>(n));
}

TEST_F(Malformed, StoAndMotorPowerBitsAreAcceptedInAnyCombination) {
  for (int st : {0x00, 0x08, 0x10, 0x18, 0x1B, 0x09}) {
    DecodedFrame d;
    ASSERT_EQ(p.decode(make(0x182, {0, 0, 0, 0, 0, st, 0, 7}), d, stats), DecodeResult::kOk) << st;
    EXPECT_EQ(d.feedback.status, st);
    EXPECT_EQ((d.feedback.status & status::kSafeTorqueOff) != 0, (st & 0x08) != 0);
    EXPECT_EQ((d.feedback.status & status::kMotorPower) != 0, (st & 0x10) != 0);
  }
  // With a fault the fault rule still holds.
  EXPECT_EQ(decode(make(0x182, {0, 0, 0, 0, 0, 0x1C, 0x00, 7})), DecodeResult::kInconsistent);
  EXPECT_EQ(decode(make(0x182, {0, 0, 0, 0, 0, 0x1C, 0x01, 7})), DecodeResult::kOk);
}

TEST_F(Malformed, EveryJointSensorReadingIsAValidAngle) {
  for (int word = 0; word < 0x8000; ++word) {
    DecodedFrame d;
    const CanFrame f = make(0x281, {word & 0xFF, word >> 8, 200});
    ASSERT_EQ(p.decode(f, d, stats), DecodeResult::kOk) << word;
    ASSERT_EQ(d.type.kind, FrameKind::kJointSensor);
    ASSERT_EQ(d.joint_sensor.raw, word & 0x3FFF);
    ASSERT_EQ(d.joint_sensor.ok, (word & 0x4000) != 0);
    ASSERT_EQ(d.joint_sensor.sequence, 200);
  }
  EXPECT_EQ(stats.accepted(), 0x8000u);
  EXPECT_EQ(stats.rejected(), 0u);
}

TEST_F(Malformed, ContradictoryFieldsAreInconsistent) {
  EXPECT_EQ(decode(make(0x181, {0, 0, 0, 0, 0, 0x04, 0x00, 0})), DecodeResult::kInconsistent);  // fault, no bits
  EXPECT_EQ(decode(make(0x181, {0, 0, 0, 0, 0, 0x01, 0x02, 0})), DecodeResult::kInconsistent);  // bits, no fault
  // EMCY of the hip (0x081) claiming to be the knee's.
  EXPECT_EQ(decode(make(0x081, {0x10, 0x23, 0x03, 0x01, 0x01, 0, 0, 0})), DecodeResult::kInconsistent);
  // Error reset code with a fault latched; a fault code without one; register vs faults.
  EXPECT_EQ(decode(make(0x081, {0x00, 0x00, 0x03, 0x00, 0x01, 0, 0, 0})), DecodeResult::kInconsistent);
  EXPECT_EQ(decode(make(0x081, {0x10, 0x23, 0x00, 0x00, 0x00, 0, 0, 0})), DecodeResult::kInconsistent);
  EXPECT_EQ(decode(make(0x081, {0x10, 0x23, 0x00, 0x00, 0x01, 0, 0, 0})), DecodeResult::kInconsistent);
  EXPECT_EQ(stats.of(DecodeResult::kInconsistent), 6u);
}

TEST_F(Malformed, HeartbeatStatesAndNmtCommandsOutsideCia301AreRejected) {
  const std::set<int> states{0x00, 0x04, 0x05, 0x7F};
  const std::set<int> commands{0x01, 0x02, 0x80, 0x81, 0x82};
  for (int v = 0; v < 256; ++v) {
    EXPECT_EQ(decode(make(0x703, {v})), states.count(v) ? DecodeResult::kOk : DecodeResult::kOutOfRange) << v;
    EXPECT_EQ(decode(make(0x000, {v, 0})), commands.count(v) ? DecodeResult::kOk : DecodeResult::kOutOfRange) << v;
    EXPECT_EQ(decode(make(0x000, {0x01, v})), v <= 127 ? DecodeResult::kOk : DecodeResult::kOutOfRange) << v;
  }
  EXPECT_EQ(stats.of(DecodeResult::kOutOfRange), (256u - 4) + (256u - 5) + 128u);
}

TEST_F(Malformed, TypedDecodersRejectOtherKinds) {
  FeedbackMessage fb;
  CommandMessage cmd;
  EXPECT_EQ(p.decode_feedback(make(0x200, {0, 0, 0, 0, 0, 0, 0, 0}), fb), DecodeResult::kWrongKind);
  EXPECT_EQ(p.decode_command(make(0x181, {0, 0, 0, 0, 0, 0, 0, 0}), cmd), DecodeResult::kWrongKind);
  EXPECT_EQ(p.decode_feedback(make(0x185, {0, 0, 0, 0, 0, 0, 0, 0}), fb), DecodeResult::kUnknownId);
  JointSensorMessage js;
  EXPECT_EQ(p.decode_joint_sensor(make(0x181, {0, 0, 0, 0, 0, 0, 0, 0}), js), DecodeResult::kWrongKind);
  EXPECT_EQ(p.decode_feedback(make(0x281, {0, 0, 0}), fb), DecodeResult::kWrongKind);
}

TEST_F(Malformed, RejectedFramesLeaveTheOutputUntouched) {
  FeedbackMessage fb;
  fb.encoder_counts = 4242;
  fb.sequence = 77;
  EXPECT_EQ(p.decode_feedback(make(0x181, {1, 2, 3, 0x00, 0x80, 0, 0, 5}), fb), DecodeResult::kOutOfRange);
  EXPECT_EQ(fb.encoder_counts, 4242);
  EXPECT_EQ(fb.sequence, 77);
  CommandMessage cmd;
  cmd.sequence = 99;
  EXPECT_EQ(p.decode_command(make(0x200, {1, 0, 0, 0, 0, 0, 0x08, 5}), cmd), DecodeResult::kReservedBits);
  EXPECT_EQ(cmd.sequence, 99);
  EXPECT_EQ(cmd.command.joints[0].duty, 0.0f);
  JointSensorMessage js;
  js.raw = 1234;
  js.sequence = 55;
  EXPECT_EQ(p.decode_joint_sensor(make(0x281, {0xFF, 0xFF, 1}), js), DecodeResult::kReservedBits);
  EXPECT_EQ(p.decode_joint_sensor(make(0x281, {0xFF, 0x3F}), js), DecodeResult::kBadLength);
  EXPECT_EQ(js.raw, 1234);
  EXPECT_EQ(js.sequence, 55);
}

}  // namespace
}  // namespace llrr::hal
