# Firmware algorithm tests (estimation, control, ...). Pure unit tests unless labelled.
# Other areas add their own tests/firmware/<name>.cmake: it is included below, so nobody
# needs to edit this file.

llrr_add_test(NAME test_joint_estimator
  SOURCES test_joint_estimator.cpp
  LIBS llrr_firmware
  LABELS unit firmware)

llrr_add_test(NAME test_controllers
  SOURCES test_pid_controller.cpp test_computed_torque.cpp test_impedance_controller.cpp
          test_controller_config.cpp
  LIBS llrr_firmware
  LABELS unit firmware)

# Controllers against the simulated plant (1 kHz ZOH, 0.1 ms RK4): tuning figures.
llrr_add_test(NAME test_control_closed_loop
  SOURCES test_control_closed_loop.cpp
  LIBS llrr_firmware llrr_sim
  LABELS closed_loop firmware
  TIMEOUT 600)

file(GLOB _extra CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${_extra})
  include(${f})
endforeach()
