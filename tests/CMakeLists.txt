include(GoogleTest)
find_package(GTest REQUIRED)

# llrr_add_test(NAME name SOURCES ... LIBS ... [LABELS ...])
# One GoogleTest executable; its cases are registered with ctest one by one.
function(llrr_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock llrr_warnings)
  target_compile_definitions(${T_NAME} PRIVATE LLRR_SOURCE_DIR="${LLRR_ROOT}" LLRR_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # Tests that run the built tools as processes: under qemu-user (cross builds) a test runs
  # emulated but the tools it starts would not, so the cross test presets leave these out.
  if("llrr_test_run_command" IN_LIST T_LIBS)
    list(APPEND T_LABELS spawns)
  endif()
  gtest_discover_tests(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} DISCOVERY_TIMEOUT 60)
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
  foreach(_dir sim host_tools hal firmware safety closed_loop can vcan)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
      add_subdirectory(${_dir})
    endif()
  endforeach()
endif()
if(LLRR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(LLRR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
