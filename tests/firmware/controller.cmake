# llrr-controller, the robot program (firmware/controller/): its command line on the host,
# and what it must not contain.
llrr_add_test(NAME controller_cli_test
  SOURCES controller_cli_test.cpp
  LIBS llrr_test_run_command
  LABELS firmware)
add_dependencies(controller_cli_test llrr-controller llrr-firmware)

# No simulation in the robot's binary: none of the plant's, the simulation extension's or the
# fault injection's symbols. The same patterns must be found in llrr-firmware (which links
# them), so a pattern that matches nothing cannot pass for a clean binary.
add_test(NAME controller_links_no_simulation
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DCLEAN=$<TARGET_FILE:llrr-controller>
                 -DCONTROL=$<TARGET_FILE:llrr-firmware> -P ${CMAKE_CURRENT_SOURCE_DIR}/scripts/no_simulation_symbols.cmake)
set_tests_properties(controller_links_no_simulation PROPERTIES LABELS "firmware")

# --sessions-dir: one new folder per session, named by its UTC start.
llrr_add_test(NAME test_session_dir
  SOURCES test_session_dir.cpp
  LIBS llrr_session_dir
  LABELS unit firmware)
