# libFuzzer targets: configure with the `fuzz` preset (clang, LLRR_BUILD_FUZZERS=ON), then run
# e.g. build/fuzz/bin/fuzz_frame_decoder tests/fuzz/corpus/frame_decoder -max_total_time=60
# (copy the corpus first if you do not want new inputs added to it).
# CI runs them for a bounded time from the ordinary build: tests/fuzz/fuzz_ci.cmake.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LLRR_BUILD_FUZZERS needs clang (libFuzzer); use the `fuzz` preset")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
list(TRANSFORM LLRR_FUZZ_SOURCES PREPEND ${LLRR_ROOT}/)
foreach(_name IN LISTS LLRR_FUZZ_TARGETS)
  add_executable(fuzz_${_name} fuzz_${_name}.cpp ${LLRR_FUZZ_SOURCES})
  target_include_directories(fuzz_${_name} PRIVATE ${LLRR_ROOT})
  target_compile_options(fuzz_${_name} PRIVATE ${LLRR_FUZZ_FLAGS})
  target_link_options(fuzz_${_name} PRIVATE ${LLRR_FUZZ_FLAGS})
  target_link_libraries(fuzz_${_name} PRIVATE llrr_warnings)
endforeach()
