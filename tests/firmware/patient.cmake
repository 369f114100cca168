# The patient profile (firmware/config/patient_profile.*). Included by tests/firmware/CMakeLists.txt.
llrr_add_test(NAME test_patient_profile SOURCES test_patient_profile.cpp LIBS llrr_firmware LABELS unit firmware)
