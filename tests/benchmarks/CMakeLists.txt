find_package(benchmark REQUIRED)
# Every bm_*.cpp here joins the one llrr_benchmarks executable.
file(GLOB _bm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bm_*.cpp)
add_executable(llrr_benchmarks ${_bm_sources})
target_link_libraries(llrr_benchmarks PRIVATE llrr_core llrr_firmware_app benchmark::benchmark_main llrr_warnings)
# bm_sim.cpp loads a shipped world file.
target_compile_definitions(llrr_benchmarks PRIVATE LLRR_SOURCE_DIR="${LLRR_ROOT}")
