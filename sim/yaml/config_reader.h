#pragma once
// One visitor to load and range-check configuration (robot description, board files,
// exercises, CAN bus descriptions). Every error names the file, line and column, the key
// path, the value and the allowed range: "FILE:LINE:COL: path.key = value: reason".
// Strict: duplicate keys, anchors/aliases, several documents, NUL bytes, invalid UTF-8,
// directories and other non-regular files are refused, and numbers follow one syntax
// (number_syntax.h; firmware/README.md, "Configuration files").
// Not real-time: used only before a session starts. Throws ConfigError, and only that.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace llrr::sim::yaml {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigReader {
 public:
  // Reads and parses a file; a syntax error becomes ConfigError "FILE:LINE:COL: ...".
  static ConfigReader load_file(const std::string& path);
  // For tests and embedded defaults: `file_label` stands in for the file name in errors.
  static ConfigReader load_string(const std::string& text, const std::string& file_label);

  ConfigReader(YAML::Node node, std::string file, std::string path);

  // Each accessor leaves `value` (the default) untouched when the key is absent, unless the
  // Required overload is used. Present keys must parse and lie in [min, max].
  void number(const char* key, double& value, double min, double max, const char* unit = "");
  void required_number(const char* key, double& value, double min, double max, const char* unit = "");
  void integer(const char* key, std::int64_t& value, std::int64_t min, std::int64_t max);
  void integer(const char* key, int& value, int min, int max);
  // Like integer(), but `0x1A0` (hexadecimal) is accepted too: for CAN ids and the like.
  void integer_or_hex(const char* key, std::int64_t& value, std::int64_t min, std::int64_t max);
  void integer_or_hex(const char* key, std::uint32_t& value, std::uint32_t min, std::uint32_t max);
  void boolean(const char* key, bool& value);
  void text(const char* key, std::string& value);
  void required_text(const char* key, std::string& value);
  void choice(const char* key, std::string& value, std::initializer_list<const char*> allowed);
  // A sequence of exactly N numbers, each in [min, max].
  template <std::size_t N>
  void numbers(const char* key, std::array<double, N>& value, double min, double max, const char* unit = "") {
    numbers_impl(key, value.data(), N, min, max, unit, false);
  }
  template <std::size_t N>
  void required_numbers(const char* key, std::array<double, N>& value, double min, double max,
                        const char* unit = "") {
    numbers_impl(key, value.data(), N, min, max, unit, true);
  }
  // A sequence of numbers of any length in [min_count, max_count].
  void number_list(const char* key, std::vector<double>& value, std::size_t min_count, std::size_t max_count,
                   double min, double max, const char* unit = "");

  bool has(const char* key) const;
  // Nested map; absent -> an empty reader (all its values keep their defaults).
  ConfigReader child(const char* key);
  ConfigReader required_child(const char* key);
  // Elements of a sequence of maps under `key` (absent -> empty).
  std::vector<ConfigReader> children(const char* key);
  // The keys of this map in file order (for maps keyed by name, e.g. joints).
  std::vector<std::string> keys() const;

  // Throws if the map holds a key that no accessor asked for (catches typos). Call last.
  void finish() const;

  [[noreturn]] void fail(const char* key, const std::string& value, const std::string& what) const;
  std::string where(const char* key) const;  // "FILE:LINE:COL: path.key" (the key's value, or this map)
  const std::string& file() const noexcept { return file_; }
  const YAML::Node& node() const noexcept { return node_; }

 private:
  void numbers_impl(const char* key, double* out, std::size_t n, double min, double max, const char* unit,
                    bool required);
  ConfigReader(YAML::Node node, std::string file, std::string path, const YAML::Mark& mark);
  static ConfigReader parse(const std::string& text, const std::string& file_label);
  double parse_number(const YAML::Node& n, const char* key) const;
  std::int64_t parse_integer(const YAML::Node& n, const char* key, bool hex_allowed, std::int64_t min,
                             std::int64_t max) const;
  YAML::Node get(const char* key);  // marks the key as visited
  YAML::Mark mark_of(const char* key) const;

  YAML::Node node_;
  YAML::Mark mark_;  // where this map starts; for an absent section, where it was looked for
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> visited_;
};

}  // namespace llrr::sim::yaml
