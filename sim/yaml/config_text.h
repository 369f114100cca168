#pragma once
// The bytes of a configuration file, checked before YAML sees them: only a readable regular
// file is read (a directory, FIFO or device is refused by name), and the text must be UTF-8
// without NUL or other control characters, so that the parser never reports a confusing
// escape error. Errors are ConfigError "PATH: reason" or "PATH:LINE:COL: reason".
#include <cstddef>
#include <string>

namespace llrr::sim::yaml {

// Larger than any configuration file, small enough that /proc/kcore or a huge log given by
// mistake is refused instead of read.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;

std::string read_config_file(const std::string& path);
// Throws at the first NUL, control character (other than tab, LF, CR) or invalid UTF-8
// sequence; `label` names the file.
void check_config_text(const std::string& text, const std::string& label);

}  // namespace llrr::sim::yaml
