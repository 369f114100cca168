# Shared test helpers. An OBJECT library, so the replaced operator new is always linked in.
add_library(llrr_test_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(llrr_test_allocation_counter PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_test_allocation_counter PRIVATE llrr_warnings)

# Runs a built tool and captures its exit code, stdout and stderr.
add_library(llrr_test_run_command STATIC run_command.cpp)
target_include_directories(llrr_test_run_command PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_test_run_command PRIVATE llrr_warnings)
