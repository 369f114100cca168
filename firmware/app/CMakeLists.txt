# What turns the firmware library into a session, in two libraries:
# - llrr_session, the core every program that drives the robot shares: the loop wiring,
#   referencing, summary.json and telemetry.csv, the SocketCAN backend (robot_backend.cpp),
#   and the session extension interface through which anything else plugs in;
# - llrr_session_sim, llrr-firmware's simulation on top of it: the plant backend, the
#   fault-injection and patient-torque specs, the plant's ground truth, the tests' probes and
#   run_session(SessionOptions), used by llrr-firmware and the closed-loop tests.
# llrr_session_cli holds the command line both programs share. No plotter: llrr-firmware runs
# the host tool llrr-report for its plots (report_tool.cpp).
add_library(llrr_session STATIC
  fault_table.cpp
  option_checks.cpp
  robot_backend.cpp
  session_core.cpp
  session_records.cpp
  session_report.cpp)
target_include_directories(llrr_session PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_session
  PUBLIC llrr_firmware
  PRIVATE llrr_cli llrr_files nlohmann_json::nlohmann_json llrr_warnings)
# The robot's backend: built where hal/socketcan is (Linux); without it a socketcan board is
# refused with "backend not built".
if(TARGET llrr_hal_socketcan)
  target_link_libraries(llrr_session PRIVATE llrr_hal_socketcan)
  target_compile_definitions(llrr_session PRIVATE LLRR_HAVE_SOCKETCAN=1)
endif()

add_library(llrr_session_cli STATIC session_cli.cpp)
target_link_libraries(llrr_session_cli PUBLIC llrr_session llrr_cli PRIVATE llrr_warnings)

add_library(llrr_session_sim STATIC
  backend_factory.cpp
  injection.cpp
  plant_truth.cpp
  report_tool.cpp
  session_sim.cpp)
target_link_libraries(llrr_session_sim
  PUBLIC llrr_session llrr_plant_backend llrr_hal_plant
  PRIVATE llrr_cli llrr_warnings)

add_executable(llrr-firmware main.cpp)
target_link_libraries(llrr-firmware PRIVATE llrr_session_sim llrr_session_cli llrr_cli llrr_warnings)
# Built together: llrr-firmware runs it for its plots (a program, not a library it links).
add_dependencies(llrr-firmware llrr-report)
