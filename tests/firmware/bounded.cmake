# Bounded validation: the walk over the first and last copy of a repeating plan against the
# exhaustive one. Included by tests/firmware/CMakeLists.txt.
llrr_add_test(NAME test_exercise_bounded_validation
  SOURCES exercise_bounded_validation_test.cpp
  LIBS llrr_firmware
  LABELS unit firmware exercise)
