# Records that are never silently lost: telemetry loss reported (exit 5), fault windows kept
# through a ring overflow, failed writes as errors naming the path, and no drop under load.
llrr_add_test(NAME test_closed_loop_records SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_records.cpp
              LIBS llrr_session_sim nlohmann_json::nlohmann_json llrr_test_run_command
              LABELS closed_loop TIMEOUT 300)
add_dependencies(test_closed_loop_records llrr-firmware)
llrr_add_test(NAME test_closed_loop_records_under_load SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_records_under_load.cpp
              LIBS nlohmann_json::nlohmann_json llrr_test_run_command
              LABELS closed_loop TIMEOUT 300)
add_dependencies(test_closed_loop_records_under_load llrr-firmware)
