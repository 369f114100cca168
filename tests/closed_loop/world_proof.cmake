# The closed-loop tests in the simulated worlds (tests/closed_loop/world_support.h): random
# start poses, model mismatch in every shipped world, the patient's own torques.
foreach(_t world_random_starts world_mismatch world_patient_effort)
  llrr_add_test(NAME test_closed_loop_${_t} SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_${_t}.cpp
                LIBS llrr_session_sim LABELS closed_loop TIMEOUT 600)
endforeach()
