#include "firmware/controller/session_dir.h"

#include <sys/stat.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace llrr::firmware {

std::string session_dir_name(std::time_t t) {
  std::tm utc{};
  gmtime_r(&t, &utc);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y%m%dT%H%M%SZ", &utc);
  return buf.data();
}

std::string create_session_dir(const std::string& root, std::time_t t) {
  std::error_code ec;
  std::filesystem::create_directories(root, ec);
  if (ec) throw std::runtime_error("--sessions-dir: cannot create " + root + ": " + ec.message());
  const std::string base = (std::filesystem::path(root) / session_dir_name(t)).string();
  for (int n = 1; n <= 100; ++n) {
    const std::string dir = n == 1 ? base : base + "-" + std::to_string(n);
    // mkdir, not create_directories: it fails on a folder that exists, so no other session's
    // record is ever written into.
    if (::mkdir(dir.c_str(), 0750) == 0) return dir;
    if (errno != EEXIST) throw std::runtime_error("--sessions-dir: cannot create " + dir + ": " + std::strerror(errno));
  }
  throw std::runtime_error("--sessions-dir: " + base + " and 99 more names exist already");
}

}  // namespace llrr::firmware
