# llrr_hal_socketcan: the SocketCAN backend (hal::RobotHardware over a CAN_RAW socket and the
# drive protocol) and the socket wrapper it shares with llrr-drive-emu. Linux only.
add_library(llrr_hal_socketcan STATIC
  can_socket.cpp
  feedback_tracker.cpp
  socketcan_config.cpp
  socketcan_hardware.cpp)
target_include_directories(llrr_hal_socketcan PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_hal_socketcan PUBLIC llrr_hal llrr_can_protocol llrr_model PRIVATE llrr_warnings)
