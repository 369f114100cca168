# llrr-firmware --list-faults against the supervisor and firmware/safety/README.md.
llrr_add_test(NAME test_fault_table
  SOURCES test_fault_table.cpp
  LIBS llrr_session_sim nlohmann_json::nlohmann_json llrr_test_run_command
  LABELS unit firmware)
add_dependencies(test_fault_table llrr-firmware)
