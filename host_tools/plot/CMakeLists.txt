# llrr_plot: CSV -> PNG via a gnuplot child process (used by llrr-sim and the firmware tools).
add_library(llrr_plot STATIC plot.cpp gnuplot_process.cpp)
target_include_directories(llrr_plot PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_plot PUBLIC llrr_files PRIVATE llrr_warnings)
