# Drive feasibility end to end (firmware/exercise/feasibility.h): llrr-firmware refuses an
# exercise beyond the drives before anything is enabled. Included by tests/closed_loop/CMakeLists.txt.
llrr_add_test(NAME test_closed_loop_feasibility SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_feasibility.cpp
              LIBS nlohmann_json::nlohmann_json llrr_test_run_command LABELS closed_loop)
add_dependencies(test_closed_loop_feasibility llrr-firmware)
