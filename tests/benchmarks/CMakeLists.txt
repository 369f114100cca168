find_package(benchmark REQUIRED)
# Every bm_*.cpp here joins the one llrr_benchmarks executable.
file(GLOB _bm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bm_*.cpp)
add_executable(llrr_benchmarks ${_bm_sources})
target_link_libraries(llrr_benchmarks PRIVATE llrr_core llrr_session_sim benchmark::benchmark_main llrr_warnings)
# The benchmarks load shipped board and world files.
target_compile_definitions(llrr_benchmarks PRIVATE LLRR_SOURCE_DIR="${LLRR_ROOT}")

# Not a timing test: every benchmark runs once, briefly, and the run fails if one of them
# could not measure what it claims (a rig that faults, a session that does not hold).
add_test(NAME benchmarks_run_clean
         COMMAND llrr_benchmarks --benchmark_min_time=0.001 --benchmark_repetitions=1)
set_tests_properties(benchmarks_run_clean PROPERTIES
                     FAIL_REGULAR_EXPRESSION "ERROR OCCURRED" TIMEOUT 300 LABELS "benchmark_smoke")
