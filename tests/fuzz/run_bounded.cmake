# cmake -DCLANGXX=... -DROOT=<repo> -DWORK=<dir> -DSECONDS=N [-DINCLUDES=a;b] -P run_bounded.cmake
# Builds each fuzz target with clang/libFuzzer/ASan/UBSan, runs it for SECONDS on a copy of
# its seed corpus. Skipped (ctest SKIP_REGULAR_EXPRESSION) only when no clang++ exists; any
# other problem fails.
include(${CMAKE_CURRENT_LIST_DIR}/sources.cmake)
if(NOT CLANGXX OR NOT EXISTS "${CLANGXX}")
  message("fuzz_bounded: SKIPPED: no clang++ found (install clang; .ci/install-deps does)")
  return()
endif()
set(_includes ${INCLUDES})
list(TRANSFORM _includes PREPEND -I)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
foreach(_name IN LISTS LLRR_FUZZ_TARGETS)
  set(_bin ${WORK}/fuzz_${_name})
  set(_sources ${LLRR_FUZZ_SOURCES_${_name}})
  list(TRANSFORM _sources PREPEND ${ROOT}/)
  set(_libs ${LLRR_FUZZ_LIBS_${_name}})
  list(TRANSFORM _libs PREPEND -l)
  execute_process(
    COMMAND ${CLANGXX} -std=c++20 -O1 -g ${LLRR_FUZZ_FLAGS} -I${ROOT} ${_includes} -DLLRR_SOURCE_DIR="${ROOT}"
            ${ROOT}/tests/fuzz/fuzz_${_name}.cpp ${_sources} ${_libs} -o ${_bin}
    RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "fuzz_bounded: building fuzz_${_name} failed (${_rc})")
  endif()
  file(COPY ${ROOT}/tests/fuzz/corpus/${_name}/ DESTINATION ${WORK}/corpus_${_name})
  message("fuzz_bounded: running fuzz_${_name} for ${SECONDS} s")
  execute_process(
    COMMAND ${_bin} ${WORK}/corpus_${_name} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
            -error_exitcode=1 -print_final_stats=1 -artifact_prefix=${WORK}/crash_${_name}_
    RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "fuzz_bounded: fuzz_${_name} failed (${_rc}); reproducer in ${WORK}/crash_${_name}_*")
  endif()
endforeach()
message("fuzz_bounded: no crash, no sanitizer report")
