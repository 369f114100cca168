include(GoogleTest)
find_package(GTest REQUIRED)

# llrr_add_test(NAME name SOURCES ... LIBS ... [LABELS ...])
# One GoogleTest executable; its cases are registered with ctest one by one.
# The suites the cross builds run under qemu-user in CI (label `cross`, built by the target
# llrr_cross_tests): the sim, firmware, safety, CAN codec and plant-backend unit suites and the
# controllers' closed loop against the plant (test_control_closed_loop). Chosen to fit the CI
# budget: qemu-user runs them about 10-20x slower than natively. Native-only: the
# bounded-validation proofs (about 20 s natively), the session-level closed-loop suites (an
# in-process session, loop and telemetry writer threads, did not finish in 600 s under
# qemu-user where it takes 0.1 s natively: not understood yet), the tests that start the built
# tools, and those that fork a child (test_sim_files, test_config_reader_strict: under
# qemu-user the forked child hangs).
set(LLRR_CROSS_SUITES
    test_sim test_sim_noalloc
    test_joint_estimator test_controllers test_control_closed_loop test_exercise test_exercise_no_alloc
    test_patient_profile
    test_supervisor_faults test_supervisor_state_machine test_fault_log_and_codes test_supervisor_realtime
    test_command_gate test_drive_enable test_frozen_encoder test_joint_sensor_check test_stop_categories
    can_codec_test can_dbc_test
    test_hal_plant test_hal_plant_world test_hal_plant_world_noalloc)

set(LLRR_TEST_TIMEOUT_SCALE 1 CACHE STRING "Multiplier of every test's timeout (the coverage preset raises it)")

function(llrr_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(T_NAME IN_LIST LLRR_CROSS_SUITES)
    list(APPEND T_LABELS cross)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock llrr_warnings)
  target_compile_definitions(${T_NAME} PRIVATE LLRR_SOURCE_DIR="${LLRR_ROOT}" LLRR_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # Timeouts only catch hangs; a slower build (Debug with --coverage) scales them.
  math(EXPR T_TIMEOUT "${T_TIMEOUT} * ${LLRR_TEST_TIMEOUT_SCALE}")
  # Tests that run the built tools as processes: under qemu-user (cross builds) a test runs
  # emulated but the tools it starts would not, so the cross test presets leave these out.
  if("llrr_test_run_command" IN_LIST T_LIBS)
    list(APPEND T_LABELS spawns)
  endif()
  # A scaled build's tests also scale the waits they bound themselves (tests/support/timeout_scale.h).
  set(_env "")
  if(NOT LLRR_TEST_TIMEOUT_SCALE EQUAL 1)
    set(_env ENVIRONMENT "LLRR_TEST_TIMEOUT_SCALE=${LLRR_TEST_TIMEOUT_SCALE}")
  endif()
  gtest_discover_tests(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} ${_env} DISCOVERY_TIMEOUT 60)
  if(T_LABELS)
    # Labels are applied by a ctest include file that runs after the discovered tests are
    # defined: passed through gtest_discover_tests, a list of labels would be flattened.
    set(_labels_file ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_labels.cmake)
    file(WRITE ${_labels_file}
         "if(${T_NAME}_TESTS)\n  set_tests_properties(\${${T_NAME}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_labels_file})
  endif()
endfunction()

if(LLRR_BUILD_TESTS)
  add_subdirectory(support)
  foreach(_dir sim host_tools hal firmware safety closed_loop can vcan layering package)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
      add_subdirectory(${_dir})
    endif()
  endforeach()
  add_custom_target(llrr_cross_tests)
  foreach(_t IN LISTS LLRR_CROSS_SUITES)
    if(TARGET ${_t})
      add_dependencies(llrr_cross_tests ${_t})
    endif()
  endforeach()
endif()
if(LLRR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(LLRR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
