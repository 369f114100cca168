# libFuzzer targets: configure with the `fuzz` preset (clang, LLRR_BUILD_FUZZERS=ON), then run
# e.g. build/fuzz/bin/fuzz_frame_decoder tests/fuzz/corpus/frame_decoder -max_total_time=60
# (copy the corpus first if you do not want new inputs added to it). README.md: the targets,
# their corpora and the measured long runs.
# CI runs them for a bounded time from the ordinary build: tests/fuzz/fuzz_ci.cmake.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LLRR_BUILD_FUZZERS needs clang (libFuzzer); use the `fuzz` preset")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
foreach(_name IN LISTS LLRR_FUZZ_TARGETS)
  set(_sources ${LLRR_FUZZ_SOURCES_${_name}})
  list(TRANSFORM _sources PREPEND ${LLRR_ROOT}/)
  add_executable(fuzz_${_name} fuzz_${_name}.cpp ${_sources})
  target_include_directories(fuzz_${_name} PRIVATE ${LLRR_ROOT})
  target_compile_definitions(fuzz_${_name} PRIVATE LLRR_SOURCE_DIR="${LLRR_ROOT}")
  target_compile_options(fuzz_${_name} PRIVATE ${LLRR_FUZZ_FLAGS})
  target_link_options(fuzz_${_name} PRIVATE ${LLRR_FUZZ_FLAGS})
  target_link_libraries(fuzz_${_name} PRIVATE llrr_warnings Eigen3::Eigen ${LLRR_FUZZ_LIBS_${_name}})
endforeach()
