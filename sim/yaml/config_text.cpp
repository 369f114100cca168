#include "sim/yaml/config_text.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "sim/yaml/config_reader.h"

namespace llrr::sim::yaml {
namespace {

class Fd {
 public:
  explicit Fd(int fd) noexcept : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const noexcept { return fd_; }

 private:
  int fd_;
};

[[noreturn]] void refuse(const std::string& path, const std::string& why) { throw ConfigError(path + ": " + why); }

std::string hex_byte(unsigned char b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(b));
  return buf;
}

// Length of the UTF-8 sequence starting at text[i], or 0 if it is invalid (overlong forms,
// surrogates and code points above U+10FFFF included).
std::size_t utf8_length(const std::string& text, std::size_t i) noexcept {
  const auto byte = [&text](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(i);
  std::size_t n = 0;
  unsigned char lo = 0x80;
  unsigned char hi = 0xBF;
  if (b0 < 0x80) return 1;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

}  // namespace

std::string read_config_file(const std::string& path) {
  if (path.empty()) throw ConfigError("configuration file path is empty");
  // O_NONBLOCK: a FIFO must be refused, not waited on; fstat on the open descriptor decides.
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
  if (fd.get() < 0) refuse(path, std::string("cannot open file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) refuse(path, std::string("cannot stat file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) refuse(path, "is a directory, not a configuration file");
  if (!S_ISREG(st.st_mode)) refuse(path, "not a regular file (a device, FIFO or socket), refused");
  std::string text;
  char buf[8192];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      refuse(path, std::string("cannot read file: ") + std::strerror(errno));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > kMaxConfigFileBytes) {
      refuse(path, "larger than " + std::to_string(kMaxConfigFileBytes) + " bytes: not a configuration file");
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

void check_config_text(const std::string& text, const std::string& label) {
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    const auto at = [&] {
      return label + ":" + std::to_string(line) + ":" + std::to_string(i - line_start + 1) + ": ";
    };
    if (b == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (b == 0) {
      throw ConfigError(at() + "NUL byte (0x00) at byte offset " + std::to_string(i) +
                        ": a configuration file is UTF-8 text");
    }
    if ((b < 0x20 && b != '\t' && b != '\r') || b == 0x7F) {
      throw ConfigError(at() + "control character " + hex_byte(b) + " at byte offset " + std::to_string(i) +
                        ": a configuration file is UTF-8 text");
    }
    const std::size_t n = utf8_length(text, i);
    if (n == 0) {
      throw ConfigError(at() + "invalid UTF-8 (byte " + hex_byte(b) + " at byte offset " + std::to_string(i) +
                        "): a configuration file is UTF-8 text");
    }
    i += n;
  }
}

}  // namespace llrr::sim::yaml
