# The robot's Debian package, built and installed into a clean root (package_test.sh says what
# is checked). Needs dpkg, cpack and systemd-analyze, which a Debian machine has.
if(TARGET llrr-controller AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  add_test(NAME package_installs_into_clean_root
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/package_test)
  set_tests_properties(package_installs_into_clean_root PROPERTIES
                       LABELS "package" TIMEOUT 300 REQUIRED_FILES "${CMAKE_BINARY_DIR}/CPackConfig.cmake")
endif()
