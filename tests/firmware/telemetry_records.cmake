# The telemetry writer's records: CSV rows, fault windows, the full-ring policies.
llrr_add_test(NAME test_telemetry_records
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_telemetry_records.cpp
  LIBS llrr_firmware
  LABELS unit firmware)
