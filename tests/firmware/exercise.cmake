# Reference trajectories and rehab exercises (firmware/trajectory, firmware/exercise).
# Included by tests/firmware/CMakeLists.txt.
llrr_add_test(NAME test_exercise
  SOURCES exercise_trajectory_test.cpp exercise_posture_test.cpp exercise_player_test.cpp
          exercise_validation_test.cpp exercise_builtin_test.cpp test_soft_stop_limits.cpp
  LIBS llrr_firmware
  LABELS unit firmware exercise)

# Its own executable: it links the counting operator new (tests/support).
llrr_add_test(NAME test_exercise_no_alloc
  SOURCES exercise_no_alloc_test.cpp
  LIBS llrr_firmware llrr_test_allocation_counter
  LABELS unit firmware exercise)
