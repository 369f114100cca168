# llrr-drive-emu: the three drives and the plant on a CAN interface. The core is a library
# (llrr_drive_emu) so the bench tests can run it in-process, on a socket or frame by frame.
add_library(llrr_drive_emu STATIC emulated_drives.cpp emulator_config.cpp emulator_runner.cpp fault_plan.cpp)
target_include_directories(llrr_drive_emu PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_drive_emu PUBLIC llrr_hal_plant llrr_can_protocol llrr_hal_socketcan
                      PRIVATE llrr_plant_backend llrr_cli llrr_warnings)

add_executable(llrr-drive-emu main.cpp)
target_link_libraries(llrr-drive-emu PRIVATE llrr_drive_emu llrr_plant_backend llrr_cli llrr_warnings)
