#pragma once
// Structural rules yaml-cpp does not enforce, checked on the parser's event stream (where
// every node still has its line and column): one document per file; no anchors or aliases
// (a value written once, in one place, and no alias bombs or cycles); keys are plain
// scalars; and no key twice in one map at any depth (yaml-cpp keeps both, and lookups see
// only the first). Errors are ConfigError "FILE:LINE:COL: ...".
#include <string>

#include <yaml-cpp/mark.h>

namespace llrr::sim::yaml {

void check_yaml_structure(const std::string& text, const std::string& label);

// "FILE:LINE:COL" (1-based), or "FILE" when the mark is unknown.
std::string position(const std::string& file, const YAML::Mark& mark);

}  // namespace llrr::sim::yaml
