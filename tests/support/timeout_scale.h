#pragma once
// Wall-clock bounds inside a test (how long to wait for a process, a frame or a file before
// calling it missing) scale with the build's LLRR_TEST_TIMEOUT_SCALE, as ctest's own timeouts
// do: an instrumented build (coverage) runs the same steps several times slower, and under
// software emulation a tool can take longer to start than a bound sized for the ci build.
// tests/CMakeLists.txt hands the scale to such builds' tests in the environment.
#include <chrono>
#include <cstdlib>

namespace llrr::test {

inline int timeout_scale() {
  const char* s = std::getenv("LLRR_TEST_TIMEOUT_SCALE");
  const int v = s != nullptr ? std::atoi(s) : 1;
  return v >= 1 ? v : 1;
}

template <class Rep, class Period>
std::chrono::duration<Rep, Period> scaled(std::chrono::duration<Rep, Period> d) {
  return d * timeout_scale();
}

}  // namespace llrr::test
