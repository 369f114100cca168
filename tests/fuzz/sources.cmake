# The code under fuzz, compiled into each fuzzer directly so it gets the fuzzer's coverage
# instrumentation and sanitizers (used by CMakeLists.txt and by run_bounded.cmake).
set(LLRR_FUZZ_SOURCES
  hal/can_protocol/drive_protocol.cpp
  host_tools/candecode/candump_line.cpp
  host_tools/candecode/frame_signals.cpp)
set(LLRR_FUZZ_TARGETS frame_decoder candump_parser)
set(LLRR_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
