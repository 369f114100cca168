#include "host_tools/candecode/candump_line.h"

namespace llrr::tools {
namespace {

constexpr std::uint32_t kErrFlag = 0x20000000u;  // CAN_ERR_FLAG in <linux/can.h>
constexpr std::uint32_t kIdMask29 = 0x1FFFFFFFu;

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) noexcept { return c == ' ' || c == '\t'; }

class Cursor {
 public:
  explicit Cursor(std::string_view s) noexcept : s_(s) {}
  bool done() const noexcept { return i_ >= s_.size(); }
  char peek() const noexcept { return done() ? '\0' : s_[i_]; }
  bool take(char c) noexcept {
    if (peek() != c || done()) return false;
    ++i_;
    return true;
  }
  char next() noexcept { return done() ? '\0' : s_[i_++]; }
  std::size_t skip_spaces() noexcept {
    const std::size_t start = i_;
    while (!done() && is_space(s_[i_])) ++i_;
    return i_ - start;
  }

 private:
  std::string_view s_;
  std::size_t i_ = 0;
};

// Reads hex byte pairs until the cursor is not on a hex digit; false on an odd digit count
// or more than `max` bytes.
bool read_hex_bytes(Cursor& c, std::uint8_t* out, std::size_t max, std::uint8_t& len) noexcept {
  std::size_t n = 0;
  while (hex_value(c.peek()) >= 0) {
    const int hi = hex_value(c.next());
    const int lo = hex_value(c.peek());
    if (lo < 0) return false;
    c.next();
    if (n >= max) return false;
    out[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  len = static_cast<std::uint8_t>(n);
  return true;
}

bool valid_fd_len(std::uint8_t n) noexcept {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

LineKind bad(const char*& why, const char* what) noexcept {
  why = what;
  return LineKind::kMalformed;
}

}  // namespace

LineKind parse_candump_line(std::string_view line, CandumpRecord& out, const char*& why) noexcept {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || is_space(line.back()))) {
    line.remove_suffix(1);
  }
  Cursor c(line);
  c.skip_spaces();
  if (c.done()) return LineKind::kBlank;

  CandumpRecord r;
  if (!c.take('(')) return bad(why, "expected '(' and a timestamp");
  int digits = 0;
  while (c.peek() >= '0' && c.peek() <= '9') {
    if (++digits > 18) return bad(why, "timestamp seconds too long");
    r.seconds = r.seconds * 10 + (c.next() - '0');
  }
  if (digits == 0 || !c.take('.')) return bad(why, "timestamp must be SECONDS.FRACTION");
  int frac_digits = 0;
  std::uint32_t frac = 0;
  while (c.peek() >= '0' && c.peek() <= '9') {
    if (++frac_digits > 9) return bad(why, "timestamp fraction longer than 9 digits");
    frac = frac * 10 + static_cast<std::uint32_t>(c.next() - '0');
  }
  if (frac_digits == 0) return bad(why, "timestamp must be SECONDS.FRACTION");
  for (int i = frac_digits; i < 9; ++i) frac *= 10;
  r.nanoseconds = frac;
  if (!c.take(')')) return bad(why, "expected ')' after the timestamp");
  if (c.skip_spaces() == 0) return bad(why, "expected a space after the timestamp");

  std::size_t n = 0;
  while (!c.done() && !is_space(c.peek())) {
    if (n >= sizeof(r.iface) - 1) return bad(why, "interface name longer than 15 characters");
    // No interface name holds a NUL; kept, it would cut the name short where it is printed.
    if (c.peek() == '\0') return bad(why, "NUL byte in the interface name");
    r.iface[n++] = c.next();
  }
  if (n == 0) return bad(why, "missing interface name");
  if (c.skip_spaces() == 0) return bad(why, "expected a space after the interface name");

  std::uint32_t id = 0;
  int id_digits = 0;
  while (hex_value(c.peek()) >= 0) {
    if (++id_digits > 8) return bad(why, "CAN id longer than 8 hex digits");
    id = id * 16 + static_cast<std::uint32_t>(hex_value(c.next()));
  }
  if (id_digits != 3 && id_digits != 8) return bad(why, "CAN id must have 3 or 8 hex digits");
  if (!c.take('#')) return bad(why, "expected '#' after the CAN id");
  if (id_digits == 3) {
    if (id > 0x7FF) return bad(why, "11-bit CAN id above 0x7FF");
    r.id = id;
  } else if (id & kErrFlag) {
    if (id & ~(kErrFlag | kIdMask29)) return bad(why, "error frame id has EFF/RTR bits set");
    r.format = CandumpFormat::kError;
    r.id = id & kIdMask29;
  } else {
    if (id & ~kIdMask29) return bad(why, "29-bit CAN id above 0x1FFFFFFF");
    r.extended = true;
    r.id = id;
  }

  if (c.take('#')) {
    if (r.format == CandumpFormat::kError) return bad(why, "error frame in CAN FD format");
    if (c.take('#')) {
      // CAN XL: reported as unsupported; its payload is not needed for that.
      r.format = CandumpFormat::kXl;
      while (!c.done() && !is_space(c.peek())) c.next();
    } else {
      r.format = CandumpFormat::kFd;
      if (hex_value(c.peek()) < 0) return bad(why, "CAN FD frame without its flags digit");
      c.next();
      if (!read_hex_bytes(c, r.data, 64, r.len)) return bad(why, "CAN FD data: odd hex digits or > 64 bytes");
      if (!valid_fd_len(r.len)) return bad(why, "CAN FD length not a valid DLC length");
    }
  } else if (c.peek() == 'R' || c.peek() == 'r') {
    if (r.format == CandumpFormat::kError) return bad(why, "error frame marked remote");
    c.next();
    r.format = CandumpFormat::kRemote;
    if (c.peek() >= '0' && c.peek() <= '8') r.len = static_cast<std::uint8_t>(c.next() - '0');
  } else {
    if (!read_hex_bytes(c, r.data, hal::kCanMaxLen, r.len)) return bad(why, "data: odd hex digits or > 8 bytes");
    // len8_dlc: an 8-byte frame whose DLC was 9..15 ("_9".."_F"); the payload is still 8.
    if (c.take('_')) {
      const int dlc = hex_value(c.next());
      if (r.len != 8 || dlc < 9) return bad(why, "'_DLC' suffix needs 8 data bytes and DLC 9..F");
    }
  }

  if (!c.done() && !is_space(c.peek())) return bad(why, "unexpected characters after the frame");
  c.skip_spaces();
  // Newer candump -L -x appends the direction: R(eceived) or T(ransmitted).
  if (c.take('R') || c.take('T')) {
    if (!c.done()) return bad(why, "unexpected characters after the direction flag");
  } else if (!c.done()) {
    return bad(why, "unexpected characters after the frame");
  }
  out = r;
  return LineKind::kRecord;
}

bool to_can_frame(const CandumpRecord& r, hal::CanFrame& out) noexcept {
  if (r.format == CandumpFormat::kFd || r.format == CandumpFormat::kXl) return false;
  out = hal::CanFrame{};
  out.id = r.id;
  out.extended = r.extended;
  out.remote = r.format == CandumpFormat::kRemote;
  out.error = r.format == CandumpFormat::kError;
  out.len = r.len > hal::kCanMaxLen ? hal::kCanMaxLen : r.len;
  if (!out.remote) {
    for (std::size_t i = 0; i < out.len; ++i) out.data[i] = r.data[i];
  }
  return true;
}

}  // namespace llrr::tools
