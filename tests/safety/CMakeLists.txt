# Safety supervisor unit tests: synthetic SupervisorInput sequences, no loop; the checks
# whose physics matter (frozen encoder) against the plant.
foreach(_t test_supervisor_faults test_supervisor_state_machine test_fault_log_and_codes
           test_supervisor_realtime test_command_gate test_drive_enable test_frozen_encoder
           test_joint_sensor_check test_stop_categories test_coast_prediction test_channel_diagnosis)
  llrr_add_test(NAME ${_t} SOURCES ${_t}.cpp LIBS llrr_firmware LABELS safety TIMEOUT 60)
endforeach()
target_link_libraries(test_supervisor_realtime PRIVATE llrr_test_allocation_counter)
target_link_libraries(test_channel_diagnosis PRIVATE llrr_test_allocation_counter)
# The frozen-encoder cases run against the plant (plant_rig.h): the sim board and its backend.
target_link_libraries(test_frozen_encoder PRIVATE llrr_session_sim)
target_link_libraries(test_supervisor_faults PRIVATE llrr_session_sim)
# The coast prediction against the plant (the boards' controller models, the plant itself).
target_link_libraries(test_coast_prediction PRIVATE llrr_session_sim)
