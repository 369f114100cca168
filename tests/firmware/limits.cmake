# Torque and acceleration caps (the controllers' output stage), the board loader's ceilings on
# safety parameters and its posture check.
llrr_add_test(NAME test_limits
  SOURCES test_output_caps.cpp test_board_ceilings.cpp test_caps_refusals.cpp
  LIBS llrr_firmware
  LABELS unit firmware)
