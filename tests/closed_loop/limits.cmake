# Limits: the plant drives' command watchdog against a stalled loop.
llrr_add_test(NAME test_closed_loop_command_timeout SOURCES ${CMAKE_CURRENT_LIST_DIR}/fault_command_timeout.cpp
              LIBS llrr_session_sim LABELS closed_loop TIMEOUT 300)
