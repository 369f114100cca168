# llrr_firmware_app: what turns the firmware library into a session: the backend factory
# (board file -> hal::RobotHardware), the session runner used by llrr-firmware and the
# closed-loop tests, the fault-injection specs and summary.json. No plotter: llrr-firmware
# runs the host tool llrr-report for its plots (report_tool.cpp).
add_library(llrr_firmware_app STATIC
  backend_factory.cpp
  fault_table.cpp
  injection.cpp
  option_checks.cpp
  plant_truth.cpp
  report_tool.cpp
  session.cpp
  session_records.cpp
  session_report.cpp)
target_include_directories(llrr_firmware_app PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_firmware_app
  PUBLIC llrr_firmware llrr_plant_backend
  PRIVATE llrr_cli llrr_files nlohmann_json::nlohmann_json llrr_warnings)
# The SocketCAN backend slots in here: link llrr_hal_socketcan PRIVATE, define
# LLRR_HAVE_SOCKETCAN=1 and fill its branch in backend_factory.cpp. Nothing else changes:
# the firmware library never knows which backend it runs on.
if(TARGET llrr_hal_socketcan)
  target_link_libraries(llrr_firmware_app PRIVATE llrr_hal_socketcan)
  target_compile_definitions(llrr_firmware_app PRIVATE LLRR_HAVE_SOCKETCAN=1)
endif()

add_executable(llrr-firmware main.cpp)
target_link_libraries(llrr-firmware PRIVATE llrr_firmware_app llrr_cli llrr_warnings)
# Built together: llrr-firmware runs it for its plots (a program, not a library it links).
add_dependencies(llrr-firmware llrr-report)
