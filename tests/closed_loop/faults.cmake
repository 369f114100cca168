# The closed-loop fault tests: one executable per fault, each a session of the firmware
# against the plant with one injected fault (tests/closed_loop/fault_support.h).
foreach(_f encoder_jump encoder_freeze drive_fault overcurrent estop overruns tracking_error limit_breach)
  llrr_add_test(NAME test_closed_loop_fault_${_f} SOURCES ${CMAKE_CURRENT_LIST_DIR}/fault_${_f}.cpp
                LIBS llrr_session_sim LABELS closed_loop TIMEOUT 300)
endforeach()
# Stop categories and scope: per-joint cuts and holds against the plant's truth.
llrr_add_test(NAME test_closed_loop_fault_reactions SOURCES ${CMAKE_CURRENT_LIST_DIR}/fault_reactions.cpp
              LIBS llrr_session_sim LABELS closed_loop TIMEOUT 300)
# A controlled stop at speed near a hard limit: it ends inside it and holds with power.
llrr_add_test(NAME test_closed_loop_stop_near_limit SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_stop_near_limit.cpp
              LIBS llrr_session_sim LABELS closed_loop TIMEOUT 300)
# A predicted hard-limit crossing the constant coast time missed: stopped with power inside.
llrr_add_test(NAME test_closed_loop_coast_limit SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_coast_limit.cpp
              LIBS llrr_session_sim LABELS closed_loop TIMEOUT 300)
# A failed motor encoder or joint sensor: the joint held on the other channel, three postures.
llrr_add_test(NAME test_closed_loop_fault_sensor_hold SOURCES ${CMAKE_CURRENT_LIST_DIR}/fault_sensor_hold.cpp
              LIBS llrr_session_sim LABELS closed_loop TIMEOUT 300)
