# Sessions on the plant backend with its world options (--world, --start-q-deg, summary.json's
# world and truth).
llrr_add_test(NAME test_closed_loop_plant_world SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_plant_world_session.cpp
              LIBS llrr_session_sim nlohmann_json::nlohmann_json llrr_test_run_command LABELS closed_loop)
add_dependencies(test_closed_loop_plant_world llrr-firmware)
