// The codec and boards/*/llrr.dbc agree, message by message and signal by signal: names,
// ids, lengths; the codec's encoding read back with the DBC's layout and scaling; and
// payloads packed from the DBC layout decoded by the codec.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "hal/can_protocol/can_config.h"
#include "hal/can_protocol/drive_protocol.h"
#include "host_tools/candecode/frame_signals.h"
#include "tests/can/dbc_reader.h"

namespace llrr::hal {
namespace {

const std::string kRoot = LLRR_SOURCE_DIR;
const std::string kDbc = kRoot + "/boards/llrr-controller/llrr.dbc";

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The shipped board's ids, with SYNC on so that the DBC's SYNC message has a counterpart.
CanConfig board_config() {
  CanConfig c = load_can_config(kRoot + "/boards/llrr-controller/can.yaml");
  c.sync_enabled = true;
  return c;
}

std::uint8_t expected_len(FrameKind k) {
  switch (k) {
    case FrameKind::kNmt: return kNmtLen;
    case FrameKind::kSync: return kSyncLen;
    case FrameKind::kCommand: return kCommandLen;
    case FrameKind::kFeedback: return kFeedbackLen;
    case FrameKind::kEmcy: return kEmcyLen;
    case FrameKind::kHeartbeat: return kHeartbeatLen;
    case FrameKind::kJointSensor: return kJointSensorLen;
    case FrameKind::kSdoRequest:
    case FrameKind::kSdoResponse: return kSdoLen;
  }
  return 0xFF;
}

// Per-signal tolerance: 1 % of one LSB, far below the quantum, above float rounding.
double tolerance(const test::DbcSignal& s) { return 0.01 * s.scale; }

class DbcAgreement : public ::testing::Test {
 protected:
  test::Dbc dbc = test::read_dbc(kDbc);
  DriveProtocol protocol{board_config()};
  std::mt19937 rng{12345};

  const test::DbcMessage& msg(const std::string& name) {
    const test::DbcMessage* m = dbc.message(name);
    if (m == nullptr) throw std::runtime_error("DBC lacks " + name);
    return *m;
  }
  // Every DBC signal of the frame, decoded from raw bytes, equals the codec's signal.
  void expect_same(const CanFrame& f, const DecodedFrame& d) {
    const test::DbcMessage& m = msg(frame_name(d.type));
    const tools::SignalList sl = tools::signals_of(d);
    ASSERT_EQ(sl.count, m.signals.size()) << m.name;
    for (std::size_t i = 0; i < sl.count; ++i) {
      const test::DbcSignal* s = m.signal(sl.items[i].name);
      ASSERT_NE(s, nullptr) << m.name << " has no signal " << sl.items[i].name;
      EXPECT_NEAR(sl.items[i].value, s->physical(s->raw(f.data)), tolerance(*s)) << m.name << "." << s->name;
      EXPECT_EQ(std::string(sl.items[i].unit), s->unit) << m.name << "." << s->name;
    }
  }
};

TEST_F(DbcAgreement, BothBoardsShipTheSameDbc) {
  EXPECT_EQ(slurp(kDbc), slurp(kRoot + "/boards/vcan-bench/llrr.dbc"));
  EXPECT_FALSE(slurp(kDbc).empty());
}

TEST_F(DbcAgreement, NodesMessagesIdsAndLengthsMatchTheCodec) {
  EXPECT_EQ(dbc.nodes, (std::vector<std::string>{"CONTROLLER", "DRIVE_HIP", "DRIVE_KNEE", "DRIVE_ANKLE"}));
  std::set<std::string> seen;
  for (const test::DbcMessage& m : dbc.messages) {
    FrameType t;
    ASSERT_TRUE(protocol.classify(m.id, t)) << m.name << " id " << m.id << " unknown to the codec";
    EXPECT_EQ(m.name, frame_name(t));
    EXPECT_EQ(m.dlc, expected_len(t.kind)) << m.name;
    const bool from_controller = t.kind == FrameKind::kNmt || t.kind == FrameKind::kSync ||
                                 t.kind == FrameKind::kCommand || t.kind == FrameKind::kSdoRequest;
    const std::string name = frame_name(t);
    EXPECT_EQ(m.transmitter, from_controller ? std::string("CONTROLLER") : "DRIVE_" + name.substr(name.rfind('_') + 1))
        << m.name;
    seen.insert(m.name);
  }
  // Conversely every id the codec knows is in the DBC (NMT, SYNC, COMMAND, 6 per drive x 3).
  int known = 0;
  for (std::uint32_t id = 0; id <= kCanStandardIdMax; ++id) {
    FrameType t;
    if (!protocol.classify(id, t)) continue;
    ++known;
    EXPECT_TRUE(seen.count(frame_name(t))) << frame_name(t) << " missing from the DBC";
  }
  EXPECT_EQ(known, 21);
  EXPECT_EQ(dbc.messages.size(), 21u);
}

TEST_F(DbcAgreement, SignalRangesMatchTheCodecScaling) {
  const test::DbcSignal& duty = *msg("COMMAND").signal("duty_knee");
  EXPECT_DOUBLE_EQ(duty.scale, 1.0 / kDutyScale);
  EXPECT_DOUBLE_EQ(duty.min, -1.0);
  EXPECT_DOUBLE_EQ(duty.max, 1.0);
  const test::DbcSignal& current = *msg("FEEDBACK_ANKLE").signal("current");
  EXPECT_DOUBLE_EQ(current.scale, 1.0 / kCurrentScale_mA);
  EXPECT_DOUBLE_EQ(current.max, 32767 / kCurrentScale_mA);
  // The status bits of hal::status sit at bit 40 + their index.
  const test::DbcMessage& fb = msg("FEEDBACK_HIP");
  EXPECT_EQ(fb.signal("status_sto")->start_bit, 40 + std::countr_zero(status::kSafeTorqueOff));
  EXPECT_EQ(fb.signal("status_motor_power")->start_bit, 40 + std::countr_zero(status::kMotorPower));
  for (const char* j : {"HIP", "KNEE", "ANKLE"}) {
    const test::DbcSignal& raw = *msg(std::string("JOINT_SENSOR_") + j).signal("joint_angle_raw");
    EXPECT_EQ(raw.length, kJointSensorWireBits);
    EXPECT_FALSE(raw.is_signed);
    EXPECT_DOUBLE_EQ(raw.max, kJointSensorRawMax);
    EXPECT_EQ(raw.unit, "counts");
  }
}

TEST_F(DbcAgreement, CodecEncodingReadsBackThroughTheDbc) {
  std::uniform_real_distribution<float> duty(-1.0f, 1.0f);
  std::uniform_real_distribution<float> amps(-32.7f, 32.7f);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::int32_t> counts(INT32_MIN, INT32_MAX);
  for (int i = 0; i < 2000; ++i) {
    Command cmd;
    for (auto& j : cmd.joints) {
      j.duty = duty(rng);
      j.enable = byte(rng) & 1;
    }
    const auto seq = static_cast<std::uint8_t>(byte(rng));
    CanFrame f;
    ASSERT_EQ(protocol.encode_command(cmd, seq, f), EncodeResult::kOk);
    const test::DbcMessage& cm = msg("COMMAND");
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const test::DbcSignal& s = *cm.signal(std::string("duty_") + kJointNames[j]);
      EXPECT_NEAR(s.physical(s.raw(f.data)), cmd.joints[j].duty, 0.5 * s.scale + 1e-7);  // quantisation
      EXPECT_EQ(cm.signal(std::string("enable_") + kJointNames[j])->raw(f.data), cmd.joints[j].enable ? 1 : 0);
    }
    EXPECT_EQ(cm.signal("sequence")->raw(f.data), seq);

    FeedbackMessage fb;
    fb.joint = static_cast<Joint>(i % 3);
    fb.encoder_counts = counts(rng);
    fb.current_A = amps(rng);
    fb.faults = static_cast<std::uint16_t>(byte(rng) & 0x7F);
    // ready, enabled, STO and motor power at random (bits 0, 1, 3, 4); fault follows the faults.
    fb.status = static_cast<std::uint16_t>((byte(rng) & 0x1B) | (fb.faults ? status::kFault : 0));
    fb.sequence = seq;
    ASSERT_EQ(protocol.encode_feedback(fb, f), EncodeResult::kOk);
    DecodedFrame d;
    ASSERT_EQ(protocol.decode(f, d), DecodeResult::kOk);
    const test::DbcMessage& fm = msg(frame_name(d.type));
    EXPECT_EQ(fm.id, f.id);
    const test::DbcSignal& enc = *fm.signal("encoder_counts");
    // The DBC carries the 24-bit image: the count modulo 2^24, signed.
    const std::int64_t wrapped = ((static_cast<std::int64_t>(fb.encoder_counts) % (1 << 24)) + (3 << 23)) % (1 << 24) - (1 << 23);
    EXPECT_EQ(enc.raw(f.data), wrapped);
    const test::DbcSignal& cur = *fm.signal("current");
    EXPECT_NEAR(cur.physical(cur.raw(f.data)), fb.current_A, 0.5 * cur.scale + 1e-6);
    EXPECT_EQ(fm.signal("status_fault")->raw(f.data), fb.faults ? 1 : 0);
    EXPECT_EQ(fm.signal("fault_encoder")->raw(f.data), (fb.faults & drive_fault::kEncoder) ? 1 : 0);
    EXPECT_EQ(fm.signal("sequence")->raw(f.data), seq);
    EXPECT_EQ(fm.signal("status_sto")->raw(f.data), (fb.status & status::kSafeTorqueOff) ? 1 : 0);
    EXPECT_EQ(fm.signal("status_motor_power")->raw(f.data), (fb.status & status::kMotorPower) ? 1 : 0);
    EXPECT_EQ(fm.signal("status_ready")->raw(f.data), (fb.status & status::kReady) ? 1 : 0);
    expect_same(f, d);

    JointSensorMessage js;
    js.joint = static_cast<Joint>((i + 1) % 3);
    js.raw = static_cast<std::uint16_t>(std::uniform_int_distribution<int>(0, kJointSensorRawMax)(rng));
    js.ok = byte(rng) & 1;
    js.sequence = seq;
    ASSERT_EQ(protocol.encode_joint_sensor(js, f), EncodeResult::kOk);
    ASSERT_EQ(protocol.decode(f, d), DecodeResult::kOk);
    const test::DbcMessage& jm = msg(frame_name(d.type));
    EXPECT_EQ(jm.id, f.id);
    EXPECT_EQ(jm.dlc, f.len);
    EXPECT_EQ(jm.name, std::string("JOINT_SENSOR_") + (js.joint == Joint::kHip ? "HIP" : js.joint == Joint::kKnee ? "KNEE" : "ANKLE"));
    EXPECT_EQ(jm.signal("joint_angle_raw")->raw(f.data), js.raw);
    EXPECT_EQ(jm.signal("joint_sensor_ok")->raw(f.data), js.ok ? 1 : 0);
    EXPECT_EQ(jm.signal("sequence")->raw(f.data), seq);
    expect_same(f, d);

    SdoMessage sdo;
    sdo.joint = static_cast<Joint>((i + 2) % 3);
    sdo.command = static_cast<std::uint8_t>(byte(rng) & 0xDF);  // scs 7 (0xE0..0xFF) is not a response
    sdo.index = static_cast<std::uint16_t>(byte(rng) | (byte(rng) << 8));
    sdo.sub_index = static_cast<std::uint8_t>(byte(rng));
    sdo.data = static_cast<std::uint32_t>(counts(rng));
    for (bool request : {true, false}) {
      ASSERT_EQ(request ? protocol.encode_sdo_request(sdo, f) : protocol.encode_sdo_response(sdo, f), EncodeResult::kOk);
      ASSERT_EQ(protocol.decode(f, d), DecodeResult::kOk);
      const test::DbcMessage& sm = msg(frame_name(d.type));
      EXPECT_EQ(sm.id, f.id);
      EXPECT_EQ(sm.signal("index")->raw(f.data), sdo.index);
      EXPECT_EQ(sm.signal("data")->raw(f.data), sdo.data);
      expect_same(f, d);
    }
  }
}

// Payloads built from the DBC alone (random in-range raw values, reserved bits zero, the
// protocol's consistency rules applied) must decode, and to the DBC's physical values.
TEST_F(DbcAgreement, DbcPackedPayloadsDecodeToTheDbcValues) {
  std::uniform_int_distribution<std::int64_t> any;
  for (const test::DbcMessage& m : dbc.messages) {
    for (int i = 0; i < 500; ++i) {
      CanFrame f;
      f.id = m.id;
      f.len = static_cast<std::uint8_t>(m.dlc);
      for (const test::DbcSignal& s : m.signals) {
        std::int64_t r = 0;
        if (!s.values.empty() && (s.name == "command" || s.name == "nmt_state")) {
          auto it = s.values.begin();
          std::advance(it, any(rng) % static_cast<std::int64_t>(s.values.size()));
          r = it->first;
        } else {
          const auto lo = static_cast<std::int64_t>(std::ceil((s.min - s.offset) / s.scale - 1e-9));
          const auto hi = static_cast<std::int64_t>(std::floor((s.max - s.offset) / s.scale + 1e-9));
          r = std::uniform_int_distribution<std::int64_t>(std::max(lo, s.raw_min()), std::min(hi, s.raw_max()))(rng);
        }
        s.put_raw(f.data, r);
      }
      // Consistency rules of PROTOCOL.md that a DBC cannot state.
      bool any_fault = false;
      for (const test::DbcSignal& s : m.signals) {
        if (s.name.rfind("fault_", 0) == 0 && s.raw(f.data)) any_fault = true;
      }
      if (const test::DbcSignal* sf = m.signal("status_fault")) sf->put_raw(f.data, any_fault ? 1 : 0);
      if (const test::DbcSignal* reg = m.signal("error_register")) {
        reg->put_raw(f.data, any_fault ? (reg->raw(f.data) | 1) : (reg->raw(f.data) & ~std::int64_t{1}));
        const test::DbcSignal& code = *m.signal("error_code");
        if (any_fault && code.raw(f.data) == 0) code.put_raw(f.data, 0x1000);
        if (!any_fault) code.put_raw(f.data, 0);
        FrameType t;
        ASSERT_TRUE(protocol.classify(m.id, t));
        m.signal("joint")->put_raw(f.data, static_cast<std::int64_t>(t.joint));
      }
      DecodedFrame d;
      ASSERT_EQ(protocol.decode(f, d), DecodeResult::kOk) << m.name << " rejected a DBC-valid payload";
      expect_same(f, d);
    }
  }
}

// Raw values a DBC signal can hold but its [min|max] excludes are rejected by the codec.
TEST_F(DbcAgreement, ValuesOutsideTheDbcRangeAreRejected) {
  int checked = 0;
  for (const test::DbcMessage& m : dbc.messages) {
    for (const test::DbcSignal& s : m.signals) {
      const auto lo = static_cast<std::int64_t>(std::ceil((s.min - s.offset) / s.scale - 1e-9));
      const auto hi = static_cast<std::int64_t>(std::floor((s.max - s.offset) / s.scale + 1e-9));
      for (const std::int64_t r : {s.raw_min(), s.raw_max()}) {
        if (r >= lo && r <= hi) continue;
        CanFrame f;
        f.id = m.id;
        f.len = static_cast<std::uint8_t>(m.dlc);
        if (m.name.rfind("NMT", 0) == 0) f.data[0] = 1;  // otherwise a valid frame
        s.put_raw(f.data, r);
        DecodedFrame d;
        EXPECT_EQ(protocol.decode(f, d), DecodeResult::kOutOfRange) << m.name << "." << s.name << " raw " << r;
        ++checked;
      }
    }
  }
  // duty x3 and current x3 (raw -32768), NMT command below and above, NMT node, EMCY joint
  // x3, heartbeat state x3 (raw above 127), SDO response command x3 (scs 7).
  EXPECT_EQ(checked, 18);
}

}  // namespace
}  // namespace llrr::hal
