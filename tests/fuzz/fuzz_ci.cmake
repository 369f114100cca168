# Included from tests/can/CMakeLists.txt (ordinary g++ or clang builds):
# - fuzz_replay_<target>: the fuzz target with a plain main() over the seed corpus (under the
#   asan preset this runs with ASan+UBSan);
# - fuzz_bounded: compiles the fuzzers with clang + libFuzzer + ASan/UBSan and runs each for
#   LLRR_FUZZ_SECONDS; fails on any crash, sanitizer report or property violation.
include(${LLRR_ROOT}/tests/fuzz/sources.cmake)
foreach(_name IN LISTS LLRR_FUZZ_TARGETS)
  add_executable(fuzz_replay_${_name} ${LLRR_ROOT}/tests/fuzz/fuzz_${_name}.cpp ${LLRR_ROOT}/tests/fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${_name} PRIVATE llrr_candump llrr_warnings)
  add_test(NAME fuzz_replay_${_name}
           COMMAND fuzz_replay_${_name} ${LLRR_ROOT}/tests/fuzz/corpus/${_name})
  set_tests_properties(fuzz_replay_${_name} PROPERTIES LABELS "fuzz;fuzz_replay" TIMEOUT 60)
endforeach()

set(LLRR_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzzer runs in the fuzz_bounded test")
find_program(LLRR_FUZZ_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
add_test(NAME fuzz_bounded
         COMMAND ${CMAKE_COMMAND} -DCLANGXX=${LLRR_FUZZ_CLANGXX} -DROOT=${LLRR_ROOT}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_bounded -DSECONDS=${LLRR_FUZZ_SECONDS}
                 -P ${LLRR_ROOT}/tests/fuzz/run_bounded.cmake)
math(EXPR _fuzz_timeout "2 * ${LLRR_FUZZ_SECONDS} + 120")
set_tests_properties(fuzz_bounded PROPERTIES LABELS "fuzz;fuzz_bounded" TIMEOUT ${_fuzz_timeout}
                     SKIP_REGULAR_EXPRESSION "fuzz_bounded: SKIPPED")
