# Closed-loop tests: the firmware against the plant backend through the session runner
# (firmware/app/session.h). Labelled closed_loop; each file is its own executable so the
# allocation counter (tests/support: a replaced operator new) stays in one binary.
llrr_add_test(NAME test_closed_loop_acceptance SOURCES test_acceptance.cpp LIBS llrr_session_sim
              LABELS closed_loop TIMEOUT 600)
llrr_add_test(NAME test_closed_loop_realtime SOURCES test_realtime_rules.cpp
              LIBS llrr_session_sim llrr_test_allocation_counter
              LABELS closed_loop)
llrr_add_test(NAME test_closed_loop_refusals SOURCES test_refusals.cpp
              LIBS llrr_session_sim nlohmann_json::nlohmann_json llrr_test_run_command
              LABELS closed_loop)
add_dependencies(test_closed_loop_refusals llrr-firmware)
llrr_add_test(NAME test_closed_loop_operator_stop SOURCES test_operator_stop.cpp
              LIBS llrr_session_sim nlohmann_json::nlohmann_json llrr_test_run_command LABELS closed_loop)
add_dependencies(test_closed_loop_operator_stop llrr-firmware)
llrr_add_test(NAME test_closed_loop_session_start SOURCES test_session_start.cpp
              LIBS llrr_session_sim nlohmann_json::nlohmann_json LABELS closed_loop)

# Colleagues' closed-loop suites (e.g. the fault tests) register themselves in *.cmake files here.
file(GLOB _closed_loop_suites CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(_suite IN LISTS _closed_loop_suites)
  include(${_suite})
endforeach()
llrr_add_test(NAME test_closed_loop_referencing SOURCES test_referencing.cpp LIBS llrr_session_sim
              LABELS closed_loop TIMEOUT 300)
llrr_add_test(NAME test_closed_loop_patient SOURCES test_patient_sessions.cpp
              LIBS llrr_session_sim nlohmann_json::nlohmann_json LABELS closed_loop)
llrr_add_test(NAME test_closed_loop_winding_thermal SOURCES test_winding_thermal.cpp LIBS llrr_session_sim
              LABELS closed_loop TIMEOUT 300)
