#pragma once
// A minimal Vector DBC reader, for tests only: messages (BO_), signals (SG_), value tables
// (VAL_) and nodes (BU_). It is the independent reference the codec is checked against, so
// it shares no code with hal/can_protocol: signals are unpacked from the DBC layout alone.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace llrr::test {

struct DbcSignal {
  std::string name;
  int start_bit = 0;
  int length = 0;
  bool little_endian = true;
  bool is_signed = false;
  double scale = 1.0;
  double offset = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::string unit;
  std::map<std::int64_t, std::string> values;  // VAL_ table, may be empty

  std::int64_t raw(const std::uint8_t* data) const;        // unpacks (Intel byte order only)
  void put_raw(std::uint8_t* data, std::int64_t raw) const;  // packs the low `length` bits
  double physical(std::int64_t r) const { return static_cast<double>(r) * scale + offset; }
  std::int64_t raw_min() const { return is_signed ? -(std::int64_t{1} << (length - 1)) : 0; }
  std::int64_t raw_max() const {
    return is_signed ? (std::int64_t{1} << (length - 1)) - 1 : (std::int64_t{1} << length) - 1;
  }
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  int dlc = 0;
  std::string transmitter;
  std::vector<DbcSignal> signals;
  const DbcSignal* signal(const std::string& n) const;
};

struct Dbc {
  std::vector<std::string> nodes;
  std::vector<DbcMessage> messages;
  const DbcMessage* message(const std::string& name) const;
};

// Throws std::runtime_error naming the line on anything it does not understand.
Dbc read_dbc(const std::string& path);

}  // namespace llrr::test
