// candump -L line parsing: every form can-utils writes, and malformed lines rejected.
#include <gtest/gtest.h>

#include <string>

#include "host_tools/candecode/candump_line.h"

namespace llrr::tools {
namespace {

CandumpRecord parse_ok(const std::string& line) {
  CandumpRecord r;
  const char* why = "";
  EXPECT_EQ(parse_candump_line(line, r, why), LineKind::kRecord) << line << ": " << why;
  return r;
}

TEST(CandumpLine, ClassicDataFrame) {
  const CandumpRecord r = parse_ok("(1700000000.123456) vcan0 181#0102030405060708");
  EXPECT_EQ(r.seconds, 1700000000);
  EXPECT_EQ(r.nanoseconds, 123456000u);
  EXPECT_STREQ(r.iface, "vcan0");
  EXPECT_EQ(r.format, CandumpFormat::kClassic);
  EXPECT_EQ(r.id, 0x181u);
  EXPECT_FALSE(r.extended);
  ASSERT_EQ(r.len, 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(r.data[i], i + 1);
  hal::CanFrame f;
  ASSERT_TRUE(to_can_frame(r, f));
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[7], 8);
  EXPECT_FALSE(f.remote || f.extended || f.error);
}

TEST(CandumpLine, OtherForms) {
  CandumpRecord r = parse_ok("(0.5) can1 7FF#");
  EXPECT_EQ(r.len, 0);
  EXPECT_EQ(r.nanoseconds, 500000000u);
  r = parse_ok("(1.000000) can0 123#R");
  EXPECT_EQ(r.format, CandumpFormat::kRemote);
  EXPECT_EQ(r.len, 0);
  r = parse_ok("(1.000000) can0 123#R5");
  EXPECT_EQ(r.len, 5);
  hal::CanFrame f;
  ASSERT_TRUE(to_can_frame(r, f));
  EXPECT_TRUE(f.remote);
  r = parse_ok("(1.000000) can0 12345678#AABB");
  EXPECT_TRUE(r.extended);
  EXPECT_EQ(r.id, 0x12345678u);
  r = parse_ok("(1.000000) can0 20000040#0000000000000000");
  EXPECT_EQ(r.format, CandumpFormat::kError);
  EXPECT_EQ(r.id, 0x40u);
  ASSERT_TRUE(to_can_frame(r, f));
  EXPECT_TRUE(f.error);
  r = parse_ok("(1.000000) can0 123##10011223344556677");
  EXPECT_EQ(r.format, CandumpFormat::kFd);
  EXPECT_EQ(r.len, 8);
  EXPECT_EQ(r.data[7], 0x77);
  EXPECT_FALSE(to_can_frame(r, f));
  r = parse_ok("(1.000000) can0 123##0000102030405060708090A0B");
  EXPECT_EQ(r.len, 12);
  r = parse_ok("(1.000000) can0 123###whatever");
  EXPECT_EQ(r.format, CandumpFormat::kXl);
  r = parse_ok("(1.000000) can0 181#0102030405060708_C");  // len8_dlc: DLC 12, 8 bytes
  EXPECT_EQ(r.len, 8);
  r = parse_ok("(1.000000) can0 181#01 T");  // newer candump -x direction flag
  EXPECT_EQ(r.len, 1);
  r = parse_ok("(1700000000.123456789) can0 181#01\r");
  EXPECT_EQ(r.nanoseconds, 123456789u);
  EXPECT_DOUBLE_EQ(r.time_s(), 1700000000.123456789);
}

TEST(CandumpLine, BlankLinesAreNotFrames) {
  CandumpRecord r;
  const char* why = "";
  EXPECT_EQ(parse_candump_line("", r, why), LineKind::kBlank);
  EXPECT_EQ(parse_candump_line("   \t\r", r, why), LineKind::kBlank);
}

TEST(CandumpLine, MalformedLinesAreRejectedWithAReason) {
  for (const char* line : {
           "garbage",
           "1700000000.1 vcan0 181#00",             // no parentheses
           "(1700000000) vcan0 181#00",             // no fraction
           "(1700000000.1234567890) vcan0 181#00",  // fraction > 9 digits
           "(12345678901234567890.1) vcan0 181#00", // seconds overflow
           "(1.1)vcan0 181#00",                     // no space
           "(1.1) vcan0",                           // no frame
           "(1.1) vcan0 181",                       // no '#'
           "(1.1) vcan0 18#00",                     // 2-digit id
           "(1.1) vcan0 1811#00",                   // 4-digit id
           "(1.1) vcan0 800#00",                    // 11-bit id above 0x7FF
           "(1.1) vcan0 E0000000#00",               // flags in a 29-bit id
           "(1.1) vcan0 181#123",                   // odd hex digits
           "(1.1) vcan0 181#010203040506070809",    // 9 bytes classic
           "(1.1) vcan0 181#0G",                    // bad hex
           "(1.1) vcan0 181#01_9",                  // len8_dlc needs 8 bytes
           "(1.1) vcan0 181#0102030405060708_7",    // len8_dlc below 9
           "(1.1) vcan0 181##",                     // FD without flags
           "(1.1) vcan0 181##1001122334455667788",  // FD length 9
           "(1.1) vcan0 20000040##100",             // error frame in FD form
           "(1.1) vcan0 20000040#R",                // error frame remote
           "(1.1) vcan0 181#00 X",                  // trailing junk
           "(1.1) vcan0 181#00 T extra",            // junk after the direction
           "(1.1) averyveryverylongname 181#00",    // iface > 15 chars
       }) {
    CandumpRecord r;
    r.id = 0xABC;
    const char* why = nullptr;
    EXPECT_EQ(parse_candump_line(line, r, why), LineKind::kMalformed) << line;
    EXPECT_NE(why, nullptr) << line;
    EXPECT_EQ(r.id, 0xABCu) << "a malformed line must not touch the record: " << line;
  }
}

}  // namespace
}  // namespace llrr::tools
