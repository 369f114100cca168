# The loop's pacing and llrr-rtcheck's measurement and verdict, on scripted clocks.
llrr_add_test(NAME test_rt_check
  SOURCES test_rt_check.cpp
  LIBS llrr_firmware
  LABELS unit firmware)
