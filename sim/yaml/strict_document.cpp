#include "sim/yaml/strict_document.h"

#include <map>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "sim/yaml/config_reader.h"

namespace llrr::sim::yaml {
namespace {

class StrictHandler final : public YAML::EventHandler {
 public:
  explicit StrictHandler(const std::string& label) : label_(label) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) {
      fail(mark, "a second YAML document: a configuration file holds exactly one");
    }
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    fail(mark, "aliases (*name) are not supported in configuration files: write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    leaf(mark, anchor, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool is_map = false;
    bool expecting_key = true;
    std::size_t elements = 0;
    std::string path;
    std::string key;  // the key whose value comes next (maps)
    std::map<std::string, YAML::Mark> keys;
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const {
    throw ConfigError(position(label_, mark) + ": " + what);
  }

  void check_anchor(const YAML::Mark& mark, YAML::anchor_t anchor) const {
    if (anchor != YAML::NullAnchor) {
      fail(mark, "anchors (&name) are not supported in configuration files: write the value out");
    }
  }

  std::string child_path(const Frame& f) const {
    if (f.is_map) return f.path.empty() ? f.key : f.path + "." + f.key;
    return f.path + "[" + std::to_string(f.elements) + "]";
  }

  bool at_key() const { return !stack_.empty() && stack_.back().is_map && stack_.back().expecting_key; }

  // A value (not a key) has been completed in the current collection.
  void value_done() {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (f.is_map) {
      f.expecting_key = true;
    } else {
      ++f.elements;
    }
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string* value) {
    check_anchor(mark, anchor);
    if (!at_key()) {
      value_done();
      return;
    }
    Frame& f = stack_.back();
    if (value == nullptr) fail(mark, (f.path.empty() ? std::string("top level") : f.path) + ": empty key");
    const std::string k = f.path.empty() ? *value : f.path + "." + *value;
    const auto [it, inserted] = f.keys.emplace(*value, mark);
    if (!inserted) {
      fail(mark, "duplicate key '" + k + "' (first at " + position(label_, it->second) +
                     "): each key may appear once per map");
    }
    f.key = *value;
    f.expecting_key = false;
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    check_anchor(mark, anchor);
    if (at_key()) {
      const Frame& f = stack_.back();
      fail(mark, (f.path.empty() ? std::string("top level") : f.path) +
                     ": a key must be a plain scalar, not a " + (is_map ? "map" : "sequence"));
    }
    Frame child;
    child.is_map = is_map;
    child.path = stack_.empty() ? std::string() : child_path(stack_.back());
    stack_.push_back(std::move(child));
  }

  void close() {
    if (!stack_.empty()) stack_.pop_back();
    value_done();
  }

  const std::string& label_;
  int documents_ = 0;
  std::vector<Frame> stack_;
};

}  // namespace

std::string position(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0 || mark.column < 0) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

void check_yaml_structure(const std::string& text, const std::string& label) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  StrictHandler handler(label);
  while (parser.HandleNextDocument(handler)) {
  }
}

}  // namespace llrr::sim::yaml
