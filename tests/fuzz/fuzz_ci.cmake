# Included from tests/can/CMakeLists.txt (ordinary g++ or clang builds):
# - fuzz_replay_<target>: the fuzz target with a plain main() over the seed corpus (under the
#   asan preset this runs with ASan+UBSan);
# - fuzz_bounded: compiles the fuzzers with clang + libFuzzer + ASan/UBSan and runs each for
#   LLRR_FUZZ_SECONDS; fails on any crash, sanitizer report or property violation.
include(${LLRR_ROOT}/tests/fuzz/sources.cmake)
foreach(_name IN LISTS LLRR_FUZZ_TARGETS)
  add_executable(fuzz_replay_${_name} ${LLRR_ROOT}/tests/fuzz/fuzz_${_name}.cpp ${LLRR_ROOT}/tests/fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${_name} PRIVATE ${LLRR_FUZZ_REPLAY_LIBS_${_name}} llrr_warnings)
  target_compile_definitions(fuzz_replay_${_name} PRIVATE LLRR_SOURCE_DIR="${LLRR_ROOT}")
  add_test(NAME fuzz_replay_${_name}
           COMMAND fuzz_replay_${_name} ${LLRR_ROOT}/tests/fuzz/corpus/${_name})
  set_tests_properties(fuzz_replay_${_name} PROPERTIES LABELS "fuzz;fuzz_replay" TIMEOUT 60)
endforeach()

# Ten seconds per target. The first six targets' clang builds took at most 147 s of CPU
# (the whole test at 15 s per target used 147 s user+sys, about 3.5 minutes of wall time on an
# idle 2-core machine); the world and patient loaders, of the same kind, add a build and 10 s each.
set(LLRR_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzzer runs in the fuzz_bounded test")
# The loaders' headers need Eigen (the robot model); clang is given the same include folders.
get_target_property(_fuzz_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
find_program(LLRR_FUZZ_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
add_test(NAME fuzz_bounded
         COMMAND ${CMAKE_COMMAND} -DCLANGXX=${LLRR_FUZZ_CLANGXX} -DROOT=${LLRR_ROOT}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_bounded -DSECONDS=${LLRR_FUZZ_SECONDS}
                 "-DINCLUDES=${_fuzz_includes}" -P ${LLRR_ROOT}/tests/fuzz/run_bounded.cmake)
list(LENGTH LLRR_FUZZ_TARGETS _fuzz_count)
math(EXPR _fuzz_timeout "${_fuzz_count} * (${LLRR_FUZZ_SECONDS} + 90) + 60")
set_tests_properties(fuzz_bounded PROPERTIES LABELS "fuzz;fuzz_bounded" TIMEOUT ${_fuzz_timeout}
                     SKIP_REGULAR_EXPRESSION "fuzz_bounded: SKIPPED")
