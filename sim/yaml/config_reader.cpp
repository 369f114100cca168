#include "sim/yaml/config_reader.h"

#include <sstream>
#include <string_view>

#include "sim/yaml/config_text.h"
#include "sim/yaml/number_syntax.h"
#include "sim/yaml/strict_document.h"

namespace llrr::sim::yaml {
namespace {

std::string format_range(double min, double max, const char* unit) {
  std::ostringstream s;
  s.precision(10);
  s << "allowed [" << min << ", " << max << "]";
  if (unit != nullptr && unit[0] != '\0') s << " " << unit;
  return s.str();
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "<sequence>";
  if (n.IsMap()) return "<map>";
  return "<null>";
}

}  // namespace

ConfigReader ConfigReader::parse(const std::string& text, const std::string& file_label) {
  check_config_text(text, file_label);
  try {
    check_yaml_structure(text, file_label);
    return ConfigReader(YAML::Load(text), file_label, "");
  } catch (const YAML::Exception& e) {  // ParserException and DeepRecursion among them
    throw ConfigError(position(file_label, e.mark) + ": malformed YAML: " + e.msg);
  }
}

ConfigReader ConfigReader::load_file(const std::string& path) { return parse(read_config_file(path), path); }

ConfigReader ConfigReader::load_string(const std::string& text, const std::string& file_label) {
  return parse(text, file_label);
}

ConfigReader::ConfigReader(YAML::Node node, std::string file, std::string path)
    : ConfigReader(node, std::move(file), std::move(path), node.Mark()) {}

ConfigReader::ConfigReader(YAML::Node node, std::string file, std::string path, const YAML::Mark& mark)
    : node_(std::move(node)),
      mark_(mark),
      file_(std::move(file)),
      path_(std::move(path)),
      visited_(std::make_shared<std::set<std::string>>()) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(position(file_, mark_) + ": " + (path_.empty() ? std::string("top level") : path_) +
                      ": expected a map of key: value, got " + scalar_text(node_));
  }
}

YAML::Mark ConfigReader::mark_of(const char* key) const {
  if (!node_.IsMap()) return mark_;
  std::string_view k(key);
  std::size_t index = 0;
  bool indexed = false;
  const std::size_t bracket = k.find('[');
  if (bracket != std::string_view::npos && k.back() == ']') {
    const std::string_view digits = k.substr(bracket + 1, k.size() - bracket - 2);
    indexed = !digits.empty() && digits.size() < 10;
    for (const char c : digits) {
      if (c < '0' || c > '9') indexed = false;
      index = index * 10 + static_cast<std::size_t>(c - '0');
    }
    k = k.substr(0, bracket);
  }
  const YAML::Node& map = node_;  // const: a lookup must not insert the key
  const YAML::Node v = map[std::string(k)];
  if (!v.IsDefined()) return mark_;
  if (indexed && v.IsSequence() && index < v.size()) return v[index].Mark();
  return v.Mark();
}

std::string ConfigReader::where(const char* key) const {
  std::string p = path_.empty() ? std::string(key) : path_ + "." + key;
  return position(file_, mark_of(key)) + ": " + p;
}

void ConfigReader::fail(const char* key, const std::string& value, const std::string& what) const {
  throw ConfigError(where(key) + " = " + value + ": " + what);
}

bool ConfigReader::has(const char* key) const { return node_.IsMap() && node_[key].IsDefined(); }

YAML::Node ConfigReader::get(const char* key) {
  visited_->insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

double ConfigReader::parse_number(const YAML::Node& n, const char* key) const {
  if (!n.IsScalar()) fail(key, scalar_text(n), "expected a number");
  double v = 0.0;
  if (const char* why = parse_decimal_real(n.Scalar(), v)) fail(key, n.Scalar(), why);
  return v;
}

std::int64_t ConfigReader::parse_integer(const YAML::Node& n, const char* key, bool hex_allowed, std::int64_t min,
                                         std::int64_t max) const {
  if (!n.IsScalar()) fail(key, scalar_text(n), "expected an integer");
  const std::string& s = n.Scalar();
  std::int64_t v = 0;
  if (const char* why = hex_allowed ? parse_integer_or_hex(s, v) : parse_decimal_integer(s, v)) fail(key, s, why);
  if (v < min || v > max) {
    std::string range = "out of range, allowed [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    if (hex_allowed && min >= 0) {
      std::ostringstream h;
      h << std::hex << std::uppercase << " (0x" << min << "..0x" << max << ")";
      range += h.str();
    }
    fail(key, s, range);
  }
  return v;
}

void ConfigReader::integer(const char* key, std::int64_t& value, std::int64_t min, std::int64_t max) {
  YAML::Node n = get(key);
  if (!n.IsDefined()) return;
  value = parse_integer(n, key, false, min, max);
}

void ConfigReader::integer(const char* key, int& value, int min, int max) {
  std::int64_t v = value;
  integer(key, v, min, max);
  value = static_cast<int>(v);
}

void ConfigReader::integer_or_hex(const char* key, std::int64_t& value, std::int64_t min, std::int64_t max) {
  YAML::Node n = get(key);
  if (!n.IsDefined()) return;
  value = parse_integer(n, key, true, min, max);
}

void ConfigReader::integer_or_hex(const char* key, std::uint32_t& value, std::uint32_t min, std::uint32_t max) {
  std::int64_t v = value;
  integer_or_hex(key, v, min, max);
  value = static_cast<std::uint32_t>(v);
}

void ConfigReader::number(const char* key, double& value, double min, double max, const char* unit) {
  YAML::Node n = get(key);
  if (!n.IsDefined()) return;
  const double v = parse_number(n, key);
  if (v < min || v > max) fail(key, n.Scalar(), "out of range, " + format_range(min, max, unit));
  value = v;
}

void ConfigReader::required_number(const char* key, double& value, double min, double max, const char* unit) {
  if (!has(key)) fail(key, "<missing>", "required key, " + format_range(min, max, unit));
  number(key, value, min, max, unit);
}

void ConfigReader::boolean(const char* key, bool& value) {
  YAML::Node n = get(key);
  if (!n.IsDefined()) return;
  const std::string s = n.IsScalar() ? n.Scalar() : scalar_text(n);
  if (s == "true") {
    value = true;
  } else if (s == "false") {
    value = false;
  } else {
    fail(key, s, "expected true or false");
  }
}

void ConfigReader::text(const char* key, std::string& value) {
  YAML::Node n = get(key);
  if (!n.IsDefined()) return;
  if (!n.IsScalar()) fail(key, scalar_text(n), "expected a string");
  value = n.Scalar();
}

void ConfigReader::required_text(const char* key, std::string& value) {
  if (!has(key)) fail(key, "<missing>", "required key");
  text(key, value);
}

void ConfigReader::choice(const char* key, std::string& value, std::initializer_list<const char*> allowed) {
  std::string v = value;
  text(key, v);
  std::string list;
  for (const char* a : allowed) {
    if (v == a) {
      value = v;
      return;
    }
    list += list.empty() ? a : std::string(", ") + a;
  }
  fail(key, v, "allowed values: " + list);
}

void ConfigReader::numbers_impl(const char* key, double* out, std::size_t n, double min, double max,
                                const char* unit, bool required) {
  if (required && !has(key)) fail(key, "<missing>", "required key: a list of " + std::to_string(n) + " numbers");
  YAML::Node node = get(key);
  if (!node.IsDefined()) return;
  if (!node.IsSequence() || node.size() != n) {
    fail(key, scalar_text(node), "expected a list of " + std::to_string(n) + " numbers");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string k = std::string(key) + "[" + std::to_string(i) + "]";
    const double v = parse_number(node[i], k.c_str());
    if (v < min || v > max) fail(k.c_str(), node[i].Scalar(), "out of range, " + format_range(min, max, unit));
    out[i] = v;
  }
}

void ConfigReader::number_list(const char* key, std::vector<double>& value, std::size_t min_count,
                               std::size_t max_count, double min, double max, const char* unit) {
  YAML::Node node = get(key);
  if (!node.IsDefined()) return;
  if (!node.IsSequence() || node.size() < min_count || node.size() > max_count) {
    fail(key, scalar_text(node),
         "expected a list of " + std::to_string(min_count) + " to " + std::to_string(max_count) + " numbers");
  }
  std::vector<double> v(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string k = std::string(key) + "[" + std::to_string(i) + "]";
    v[i] = parse_number(node[i], k.c_str());
    if (v[i] < min || v[i] > max) fail(k.c_str(), node[i].Scalar(), "out of range, " + format_range(min, max, unit));
  }
  value = std::move(v);
}

ConfigReader ConfigReader::child(const char* key) {
  YAML::Node n = get(key);
  const std::string p = path_.empty() ? std::string(key) : path_ + "." + key;
  if (!n.IsDefined() || n.IsNull()) {
    return ConfigReader(YAML::Node(YAML::NodeType::Map), file_, p, n.IsDefined() ? n.Mark() : mark_);
  }
  if (!n.IsMap()) fail(key, scalar_text(n), "expected a map");
  return ConfigReader(n, file_, p, n.Mark());
}

ConfigReader ConfigReader::required_child(const char* key) {
  if (!has(key)) fail(key, "<missing>", "required section");
  return child(key);
}

std::vector<ConfigReader> ConfigReader::children(const char* key) {
  YAML::Node n = get(key);
  std::vector<ConfigReader> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, scalar_text(n), "expected a list");
  const std::string p = path_.empty() ? std::string(key) : path_ + "." + key;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string pi = p + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw ConfigError(position(file_, n[i].Mark()) + ": " + pi + ": expected a map");
    out.push_back(ConfigReader(n[i], file_, pi, n[i].Mark()));
  }
  return out;
}

std::vector<std::string> ConfigReader::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

void ConfigReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (visited_->count(k) == 0) {
      const std::string p = path_.empty() ? k : path_ + "." + k;
      throw ConfigError(position(file_, kv.first.Mark()) + ": " + p + ": unknown key (check spelling)");
    }
  }
}

}  // namespace llrr::sim::yaml
