# Assist as needed: the tracking-error limit following the impedance controller's guidance.
llrr_add_test(NAME test_closed_loop_guidance_corridor SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_guidance_corridor.cpp
              LIBS llrr_session_sim LABELS closed_loop TIMEOUT 300)
