#include "host_tools/candecode/decode_log.h"

#include <cstdio>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <streambuf>
#include <string>

#include "host_tools/candecode/candump_line.h"
#include "host_tools/candecode/frame_signals.h"

namespace llrr::tools {
namespace {

constexpr std::uint32_t kErrFlag = 0x20000000u;

struct Outcome {
  const char* frame = nullptr;  // DBC name, or nullptr when undecodable
  const char* reason = "";
  SignalList signals;
};

Outcome decode_record(const CandumpRecord& r, const hal::DriveProtocol& protocol) {
  Outcome o;
  if (r.format == CandumpFormat::kError) {
    o.frame = kErrorFrameName;
    o.signals = error_frame_signals(r.id, r.data, r.len);
    return o;
  }
  if (r.format == CandumpFormat::kFd) {
    o.reason = "CAN FD frame (unsupported)";
    return o;
  }
  if (r.format == CandumpFormat::kXl) {
    o.reason = "CAN XL frame (unsupported)";
    return o;
  }
  if (r.format == CandumpFormat::kRemote) {
    o.reason = "remote frame (unsupported)";
    return o;
  }
  if (r.extended) {
    o.reason = "29-bit id (unsupported)";
    return o;
  }
  hal::CanFrame f;
  to_can_frame(r, f);
  hal::DecodedFrame d;
  const hal::DecodeResult res = protocol.decode(f, d);
  if (res != hal::DecodeResult::kOk) {
    o.reason = hal::to_string(res);
    return o;
  }
  o.frame = hal::frame_name(d.type);
  o.signals = signals_of(d);
  return o;
}

std::uint32_t printed_id(const CandumpRecord& r) {
  return r.format == CandumpFormat::kError ? (r.id | kErrFlag) : r.id;
}

std::string hex_data(const CandumpRecord& r) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string s;
  for (std::size_t i = 0; i < r.len; ++i) {
    s += kHex[r.data[i] >> 4];
    s += kHex[r.data[i] & 0xF];
  }
  return s;
}

std::string time_text(const CandumpRecord& r) {
  char buf[48];
  if (r.nanoseconds % 1000 == 0) {
    std::snprintf(buf, sizeof buf, "%lld.%06u", static_cast<long long>(r.seconds), r.nanoseconds / 1000);
  } else {
    std::snprintf(buf, sizeof buf, "%lld.%09u", static_cast<long long>(r.seconds), r.nanoseconds);
  }
  return buf;
}

void print_text(const CandumpRecord& r, const Outcome& o, std::ostream& out) {
  char id[16];
  std::snprintf(id, sizeof id, r.extended || r.format == CandumpFormat::kError ? "%08X" : "%03X", printed_id(r));
  out << time_text(r) << ' ' << r.iface << ' ' << id << ' ';
  if (o.frame == nullptr) {
    out << "UNDECODABLE (" << o.reason << ") data=" << hex_data(r) << '\n';
    return;
  }
  out << o.frame;
  for (std::size_t i = 0; i < o.signals.count; ++i) {
    const Signal& s = o.signals.items[i];
    char v[32];
    if (s.integral) {
      std::snprintf(v, sizeof v, "%.0f", s.value);
    } else {
      std::snprintf(v, sizeof v, "%.6g", s.value);
    }
    out << ' ' << s.name << '=' << v;
    if (s.unit[0] != '\0') out << ' ' << s.unit;
  }
  out << '\n';
}

void print_json(const CandumpRecord& r, const Outcome& o, std::ostream& out) {
  nlohmann::json j;
  j["t"] = r.time_s();
  j["iface"] = r.iface;
  j["id"] = printed_id(r);
  nlohmann::json signals = nlohmann::json::object();
  for (std::size_t i = 0; i < o.signals.count; ++i) {
    const Signal& s = o.signals.items[i];
    if (s.integral) {
      signals[s.name] = static_cast<std::int64_t>(s.value);
    } else {
      signals[s.name] = s.value;
    }
  }
  j["signals"] = signals;
  if (o.frame == nullptr) {
    j["frame"] = nullptr;
    j["undecodable"] = o.reason;
    j["data"] = hex_data(r);
  } else {
    j["frame"] = o.frame;
  }
  // ASCII only: a non-ASCII character becomes a \uXXXX escape and each invalid UTF-8
  // sequence (interface names are bytes, not text) becomes \ufffd, so any log gives valid JSON.
  out << j.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace) << '\n';
}

enum class LineRead : std::uint8_t { kLine, kTooLong, kEnd };

// Reads one line, without its '\n', of at most kMaxLineBytes. A longer line is reported as
// soon as the bound is crossed and the rest of it is skipped on the next call, so a stream
// without newlines (/dev/zero) costs bounded memory.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(*in.rdbuf()) {}

  LineRead next(std::string& line) {
    line.clear();
    if (skipping_) {
      skipping_ = false;
      for (int c = in_.sbumpc(); c != '\n'; c = in_.sbumpc()) {
        if (c == std::char_traits<char>::eof()) return LineRead::kEnd;
      }
    }
    for (int c = in_.sbumpc();; c = in_.sbumpc()) {
      if (c == std::char_traits<char>::eof()) return line.empty() ? LineRead::kEnd : LineRead::kLine;
      if (c == '\n') return LineRead::kLine;
      if (line.size() == kMaxLineBytes) {
        skipping_ = true;
        return LineRead::kTooLong;
      }
      line.push_back(static_cast<char>(c));
    }
  }

 private:
  std::streambuf& in_;
  bool skipping_ = false;
};

}  // namespace

DecodeLogSummary decode_log(std::istream& in, const std::string& source, const hal::DriveProtocol& protocol,
                            bool json, std::ostream& out, std::ostream& err) {
  DecodeLogSummary summary;
  std::string line;
  line.reserve(kMaxLineBytes);
  std::uint64_t line_no = 0;
  LineReader reader(in);
  for (LineRead got = reader.next(line); got != LineRead::kEnd; got = reader.next(line)) {
    ++line_no;
    if (got == LineRead::kTooLong) {
      ++summary.malformed_lines;
      err << source << ':' << line_no << ": malformed: line longer than " << kMaxLineBytes << " bytes (skipped)\n";
      continue;
    }
    CandumpRecord r;
    const char* why = "";
    const LineKind kind = parse_candump_line(line, r, why);
    if (kind == LineKind::kBlank) continue;
    if (kind == LineKind::kMalformed) {
      ++summary.malformed_lines;
      err << source << ':' << line_no << ": malformed: " << why << ": " << line << '\n';
      continue;
    }
    ++summary.frames;
    const Outcome o = decode_record(r, protocol);
    if (o.frame == nullptr) {
      ++summary.undecodable;
      ++summary.undecodable_by_reason[o.reason];
    } else {
      ++summary.decoded_by_frame[o.frame];
    }
    if (json) {
      print_json(r, o, out);
    } else {
      print_text(r, o, out);
    }
  }
  return summary;
}

void print_summary(const DecodeLogSummary& s, std::ostream& err) {
  err << "llrr-candecode: " << s.frames << " frames";
  for (const auto& [name, n] : s.decoded_by_frame) err << ", " << name << ' ' << n;
  err << "; undecodable " << s.undecodable;
  for (const auto& [why, n] : s.undecodable_by_reason) err << " (" << why << ": " << n << ')';
  err << "; malformed lines " << s.malformed_lines << '\n';
}

}  // namespace llrr::tools
