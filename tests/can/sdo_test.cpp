// The drives' minimal SDO server (hal/can_protocol/sdo.h) against frames written byte by byte
// from the CiA 301 layout (../shared/REFERENCES.md, "SDO"): byte 0 command specifier, bytes 1-2
// index little-endian, byte 3 sub-index, bytes 4-7 data little-endian; upload request 0x40,
// expedited upload answer 0x4F / 0x4B / 0x47 / 0x43 for 1 / 2 / 3 / 4 bytes, abort 0x80 with
// the abort code in bytes 4-7. The expected bytes here are not produced by the code under test.
#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "hal/can_protocol/drive_protocol.h"
#include "hal/can_protocol/sdo.h"

namespace llrr::hal {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

class Sdo : public ::testing::Test {
 protected:
  DriveProtocol protocol{CanConfig{}};
  sdo::ServerObjects objects{0x00000000, 0x11, 100, 0x4C4C5252, 0x00000101, 0x00010002, 1002};

  // A request as a client on the bus sends it to the knee (node 2): 0x602.
  Bytes serve(const Bytes& request) {
    CanFrame in;
    in.id = 0x602;
    in.len = 8;
    std::memcpy(in.data, request.data(), 8);
    DecodedFrame d;
    EXPECT_EQ(protocol.decode(in, d), DecodeResult::kOk);
    EXPECT_EQ(d.type.kind, FrameKind::kSdoRequest);
    EXPECT_EQ(d.type.joint, Joint::kKnee);
    CanFrame out;
    EXPECT_EQ(protocol.encode_sdo_response(sdo::serve(d.sdo, objects), out), EncodeResult::kOk);
    EXPECT_EQ(out.id, 0x582u) << "answers on 0x580 + node";
    EXPECT_EQ(out.len, 8);
    Bytes b{};
    std::memcpy(b.data(), out.data, 8);
    return b;
  }
};

TEST_F(Sdo, ExpeditedUploadsOfTheServedObjects) {
  EXPECT_EQ(serve({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}), (Bytes{0x43, 0x00, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(serve({0x40, 0x01, 0x10, 0x00, 0, 0, 0, 0}), (Bytes{0x4F, 0x01, 0x10, 0x00, 0x11, 0x00, 0x00, 0x00}));
  EXPECT_EQ(serve({0x40, 0x17, 0x10, 0x00, 0, 0, 0, 0}), (Bytes{0x4B, 0x17, 0x10, 0x00, 0x64, 0x00, 0x00, 0x00}));
  EXPECT_EQ(serve({0x40, 0x18, 0x10, 0x00, 0, 0, 0, 0}), (Bytes{0x4F, 0x18, 0x10, 0x00, 0x04, 0x00, 0x00, 0x00}));
  EXPECT_EQ(serve({0x40, 0x18, 0x10, 0x01, 0, 0, 0, 0}), (Bytes{0x43, 0x18, 0x10, 0x01, 0x52, 0x52, 0x4C, 0x4C}));
  EXPECT_EQ(serve({0x40, 0x18, 0x10, 0x02, 0, 0, 0, 0}), (Bytes{0x43, 0x18, 0x10, 0x02, 0x01, 0x01, 0x00, 0x00}));
  EXPECT_EQ(serve({0x40, 0x18, 0x10, 0x03, 0, 0, 0, 0}), (Bytes{0x43, 0x18, 0x10, 0x03, 0x02, 0x00, 0x01, 0x00}));
  EXPECT_EQ(serve({0x40, 0x18, 0x10, 0x04, 0, 0, 0, 0}), (Bytes{0x43, 0x18, 0x10, 0x04, 0xEA, 0x03, 0x00, 0x00}));
}

TEST_F(Sdo, EverythingElseIsAbortedWithItsCiA301Code) {
  // 0x06020000 object does not exist.
  EXPECT_EQ(serve({0x40, 0x00, 0x20, 0x00, 0, 0, 0, 0}), (Bytes{0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06}));
  EXPECT_EQ(serve({0x40, 0x16, 0x10, 0x01, 0, 0, 0, 0}), (Bytes{0x80, 0x16, 0x10, 0x01, 0x00, 0x00, 0x02, 0x06}));
  // 0x06090011 sub-index does not exist.
  EXPECT_EQ(serve({0x40, 0x18, 0x10, 0x05, 0, 0, 0, 0}), (Bytes{0x80, 0x18, 0x10, 0x05, 0x11, 0x00, 0x09, 0x06}));
  EXPECT_EQ(serve({0x40, 0x00, 0x10, 0x01, 0, 0, 0, 0}), (Bytes{0x80, 0x00, 0x10, 0x01, 0x11, 0x00, 0x09, 0x06}));
  // REFERENCES.md's example download, 1016h:01 = 0x007F012C: the object does not exist here.
  EXPECT_EQ(serve({0x23, 0x16, 0x10, 0x01, 0x2C, 0x01, 0x7F, 0x00}),
            (Bytes{0x80, 0x16, 0x10, 0x01, 0x00, 0x00, 0x02, 0x06}));
  // A download to a served object: 0x06010002 attempt to write a read-only object.
  EXPECT_EQ(serve({0x2B, 0x17, 0x10, 0x00, 0xE8, 0x03, 0, 0}), (Bytes{0x80, 0x17, 0x10, 0x00, 0x02, 0x00, 0x01, 0x06}));
  // Segmented upload segment (0x60) and block upload (0xA0): 0x05040001 command not valid.
  EXPECT_EQ(serve({0x60, 0x18, 0x10, 0x01, 0, 0, 0, 0}), (Bytes{0x80, 0x18, 0x10, 0x01, 0x01, 0x00, 0x04, 0x05}));
  EXPECT_EQ(serve({0xA0, 0x18, 0x10, 0x01, 0, 0, 0, 0}), (Bytes{0x80, 0x18, 0x10, 0x01, 0x01, 0x00, 0x04, 0x05}));
}

// The controller's side: the request it sends, and how it reads answers of every kind.
TEST_F(Sdo, ClientRequestsAndReadsAnswers) {
  CanFrame f;
  ASSERT_EQ(protocol.encode_sdo_request(sdo::upload_request(Joint::kAnkle, 0x1018, 3), f), EncodeResult::kOk);
  EXPECT_EQ(f.id, 0x603u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ((Bytes{f.data[0], f.data[1], f.data[2], f.data[3], f.data[4], f.data[5], f.data[6], f.data[7]}),
            (Bytes{0x40, 0x18, 0x10, 0x03, 0, 0, 0, 0}));
  auto answer = [&](const Bytes& b, std::uint16_t index, std::uint8_t sub, std::uint32_t& v, int& n) {
    CanFrame in;
    in.id = 0x583;
    in.len = 8;
    std::memcpy(in.data, b.data(), 8);
    SdoMessage m;
    EXPECT_EQ(protocol.decode_sdo_response(in, m), DecodeResult::kOk);
    return sdo::read_upload_response(m, index, sub, v, n);
  };
  std::uint32_t v = 0;
  int n = 0;
  EXPECT_EQ(answer({0x43, 0x18, 0x10, 0x03, 0x78, 0x56, 0x34, 0x12}, 0x1018, 3, v, n), sdo::UploadResult::kValue);
  EXPECT_EQ(v, 0x12345678u);
  EXPECT_EQ(n, 4);
  EXPECT_EQ(answer({0x4B, 0x17, 0x10, 0x00, 0x64, 0x00, 0xAA, 0xBB}, 0x1017, 0, v, n), sdo::UploadResult::kValue);
  EXPECT_EQ(v, 100u) << "unused bytes are ignored";
  EXPECT_EQ(n, 2);
  EXPECT_EQ(answer({0x80, 0x18, 0x10, 0x03, 0x00, 0x00, 0x02, 0x06}, 0x1018, 3, v, n), sdo::UploadResult::kAborted);
  EXPECT_EQ(v, sdo::abort_code::kNoObject);
  EXPECT_EQ(answer({0x43, 0x18, 0x10, 0x02, 1, 2, 3, 4}, 0x1018, 3, v, n), sdo::UploadResult::kOther)
      << "another sub-index: not the answer awaited";
  EXPECT_EQ(answer({0x41, 0x18, 0x10, 0x03, 20, 0, 0, 0}, 0x1018, 3, v, n), sdo::UploadResult::kMalformed)
      << "a segmented upload is not served";
  // Server command specifier 7 is not CiA 301: rejected by the codec.
  CanFrame bad;
  bad.id = 0x583;
  bad.len = 8;
  bad.data[0] = 0xE0;
  SdoMessage m;
  EXPECT_EQ(protocol.decode_sdo_response(bad, m), DecodeResult::kOutOfRange);
  bad.len = 7;
  EXPECT_EQ(protocol.decode_sdo_response(bad, m), DecodeResult::kBadLength);
}

}  // namespace
}  // namespace llrr::hal
