#pragma once
// A board's backend that cannot be built: an unknown backend.type, a backend not built into
// this binary, a world file that does not load. Thrown before a session starts; the message
// names the file and what is wrong.
#include <stdexcept>

namespace llrr::firmware {

class BackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace llrr::firmware
