# The board loader's posture consistency check (firmware/config/posture_check.h).
llrr_add_test(NAME test_posture_check
  SOURCES test_posture_check.cpp
  LIBS llrr_firmware
  LABELS unit firmware)
