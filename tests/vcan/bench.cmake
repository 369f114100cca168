# SocketCAN backend and drive-emulator tests (h-socketcan). Included from CMakeLists.txt.
# socketcan_logic_test runs on the host (no socket); the others need vcan (label vcan:
# they run inside the bench VM, see README.md).
set(_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench)
llrr_add_test(NAME socketcan_logic_test SOURCES ${_bench}/socketcan_logic_test.cpp
              LIBS llrr_hal_socketcan llrr_drive_emu llrr_session_sim LABELS socketcan)
llrr_add_test(NAME can_socket_test SOURCES ${_bench}/can_socket_test.cpp
              LIBS llrr_hal_socketcan llrr_drive_emu LABELS vcan TIMEOUT 120)
llrr_add_test(NAME socketcan_backend_test SOURCES ${_bench}/socketcan_backend_test.cpp
              LIBS llrr_hal_socketcan llrr_drive_emu LABELS vcan TIMEOUT 120)
llrr_add_test(NAME socketcan_noalloc_test SOURCES ${_bench}/socketcan_noalloc_test.cpp
              LIBS llrr_hal_socketcan llrr_drive_emu llrr_test_allocation_counter LABELS vcan TIMEOUT 120)
llrr_add_test(NAME bench_closed_loop_test SOURCES ${_bench}/bench_closed_loop_test.cpp
              LIBS llrr_session_sim llrr_hal_socketcan llrr_drive_emu LABELS vcan TIMEOUT 300)
llrr_add_test(NAME bench_world_test SOURCES ${_bench}/bench_world_test.cpp
              LIBS llrr_session_sim llrr_hal_socketcan llrr_drive_emu LABELS vcan TIMEOUT 300)
llrr_add_test(NAME candump_capture_test SOURCES ${_bench}/candump_capture_test.cpp
              LIBS llrr_session_sim llrr_hal_socketcan llrr_drive_emu llrr_test_run_command nlohmann_json::nlohmann_json
              LABELS vcan TIMEOUT 180)
llrr_add_test(NAME session_restart_test SOURCES ${_bench}/session_restart_test.cpp
              LIBS llrr_session_sim llrr_hal_socketcan llrr_drive_emu llrr_test_run_command LABELS vcan TIMEOUT 300)
llrr_add_test(NAME bus_timing_test SOURCES ${_bench}/bus_timing_test.cpp
              LIBS llrr_session_sim llrr_hal_socketcan llrr_drive_emu llrr_test_run_command LABELS vcan TIMEOUT 300)
# The in-VM run needs the tools these tests start as child processes.
add_dependencies(candump_capture_test llrr-drive-emu llrr-candecode)
add_dependencies(session_restart_test llrr-drive-emu llrr-firmware)
# llrr-controller (the robot program) on the bench, against llrr-firmware's record of the same run.
llrr_add_test(NAME controller_session_test SOURCES ${_bench}/controller_session_test.cpp
              LIBS llrr_hal_socketcan llrr_drive_emu llrr_test_run_command nlohmann_json::nlohmann_json
              LABELS vcan TIMEOUT 300)
add_dependencies(controller_session_test llrr-controller llrr-firmware)
