#include "tests/can/dbc_reader.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace llrr::test {

std::int64_t DbcSignal::raw(const std::uint8_t* data) const {
  if (!little_endian) throw std::runtime_error("Motorola byte order not supported by this reader");
  std::uint64_t v = 0;
  for (int i = 0; i < length; ++i) {
    const int bit = start_bit + i;
    if ((data[bit / 8] >> (bit % 8)) & 1u) v |= std::uint64_t{1} << i;
  }
  if (is_signed && ((v >> (length - 1)) & 1u)) return static_cast<std::int64_t>(v) - (std::int64_t{1} << length);
  return static_cast<std::int64_t>(v);
}

void DbcSignal::put_raw(std::uint8_t* data, std::int64_t r) const {
  const auto v = static_cast<std::uint64_t>(r);
  for (int i = 0; i < length; ++i) {
    const int bit = start_bit + i;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
    if ((v >> i) & 1u) {
      data[bit / 8] = static_cast<std::uint8_t>(data[bit / 8] | mask);
    } else {
      data[bit / 8] = static_cast<std::uint8_t>(data[bit / 8] & ~mask);
    }
  }
}

const DbcSignal* DbcMessage::signal(const std::string& n) const {
  for (const DbcSignal& s : signals) {
    if (s.name == n) return &s;
  }
  return nullptr;
}

const DbcMessage* Dbc::message(const std::string& n) const {
  for (const DbcMessage& m : messages) {
    if (m.name == n) return &m;
  }
  return nullptr;
}

Dbc read_dbc(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  static const std::regex kBo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)");
  static const std::regex kSg(
      R"(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([-+0-9.eE]+),([-+0-9.eE]+)\)\s*\[([-+0-9.eE]+)\|([-+0-9.eE]+)\]\s*\"([^\"]*)\"\s+([\w,]+)\s*$)");
  static const std::regex kBu(R"(^BU_\s*:(.*)$)");
  static const std::regex kVal(R"(^VAL_\s+(\d+)\s+(\w+)\s+(.*);\s*$)");
  static const std::regex kValPair(R"((-?\d+)\s+\"([^\"]*)\")");
  Dbc dbc;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::smatch m;
    const std::string where = path + ":" + std::to_string(line_no);
    if (std::regex_match(line, m, kBo)) {
      DbcMessage msg;
      msg.id = static_cast<std::uint32_t>(std::stoul(m[1]));
      msg.name = m[2];
      msg.dlc = std::stoi(m[3]);
      msg.transmitter = m[4];
      dbc.messages.push_back(msg);
    } else if (line.rfind(" SG_", 0) == 0) {
      if (!std::regex_match(line, m, kSg)) throw std::runtime_error(where + ": cannot parse signal");
      if (dbc.messages.empty()) throw std::runtime_error(where + ": signal outside a message");
      DbcSignal s;
      s.name = m[1];
      s.start_bit = std::stoi(m[2]);
      s.length = std::stoi(m[3]);
      s.little_endian = m[4] == "1";
      s.is_signed = m[5] == "-";
      s.scale = std::stod(m[6]);
      s.offset = std::stod(m[7]);
      s.min = std::stod(m[8]);
      s.max = std::stod(m[9]);
      s.unit = m[10];
      dbc.messages.back().signals.push_back(s);
    } else if (std::regex_match(line, m, kBu)) {
      std::istringstream names(m[1].str());
      for (std::string n; names >> n;) dbc.nodes.push_back(n);
    } else if (std::regex_match(line, m, kVal)) {
      const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
      DbcSignal* sig = nullptr;
      for (DbcMessage& msg : dbc.messages) {
        if (msg.id != id) continue;
        for (DbcSignal& s : msg.signals) {
          if (s.name == m[2]) sig = &s;
        }
      }
      if (sig == nullptr) throw std::runtime_error(where + ": VAL_ for an unknown signal");
      const std::string pairs = m[3];
      for (auto it = std::sregex_iterator(pairs.begin(), pairs.end(), kValPair); it != std::sregex_iterator(); ++it) {
        sig->values[std::stoll((*it)[1])] = (*it)[2];
      }
    } else if (line.rfind("BO_", 0) == 0 || line.rfind("SG_", 0) == 0) {
      throw std::runtime_error(where + ": cannot parse");
    }
  }
  return dbc;
}

}  // namespace llrr::test
