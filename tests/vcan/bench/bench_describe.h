#pragma once
// A session's end, reason and faults in one line, for the bench tests' failure messages.
#include <string>

#include "firmware/app/session.h"

namespace llrr::bench {

inline std::string describe(const firmware::SessionResult& r) {
  std::string s = std::string(firmware::session_end_name(r.end)) + ": " + r.reason + "; faults:";
  for (const auto& f : r.faults) {
    s += std::string(" ") + firmware::fault_name(f.code) + "@" + std::to_string(f.t_s) + "(j" + std::to_string(f.joint) + ")";
  }
  return s;
}

}  // namespace llrr::bench
