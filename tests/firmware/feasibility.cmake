# Drive feasibility of exercises (firmware/exercise/feasibility.h): the pre-start check that the
# drives can deliver the plan's voltage and current. Included by tests/firmware/CMakeLists.txt.
llrr_add_test(NAME test_exercise_feasibility
  SOURCES exercise_feasibility_test.cpp
  LIBS llrr_firmware
  LABELS unit firmware exercise)
