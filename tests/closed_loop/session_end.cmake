# The end of a session: the rest move, the lowering, and what the leg does once the drives are off.
llrr_add_test(NAME test_closed_loop_session_end SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_session_end.cpp
              LIBS llrr_session_sim LABELS closed_loop TIMEOUT 600)
