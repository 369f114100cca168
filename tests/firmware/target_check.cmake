# `llrr-controller --check`'s judgement on scripted system facts, and its reading of this
# machine (no CAN controller here: the check must fail cleanly, naming the interface).
if(TARGET llrr_target_check)
  llrr_add_test(NAME test_target_check
    SOURCES test_target_check.cpp
    LIBS llrr_target_check
    LABELS unit firmware)
endif()
