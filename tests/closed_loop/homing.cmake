# End-stop homing (--home) on the plant backend in a world of the robot alone: offsets against
# the truth from many start poses, refusals, and the failures of a missing stop and a clamped joint.
llrr_add_test(NAME test_closed_loop_homing SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_homing.cpp
              LIBS llrr_session_sim nlohmann_json::nlohmann_json llrr_test_run_command
              LABELS closed_loop TIMEOUT 300)
add_dependencies(test_closed_loop_homing llrr-firmware)
llrr_add_test(NAME test_closed_loop_homing_realtime SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_homing_realtime.cpp
              LIBS llrr_session_sim llrr_test_allocation_counter LABELS closed_loop)
