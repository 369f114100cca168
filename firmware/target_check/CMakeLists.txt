# llrr_target_check: `llrr-controller --check`, is this machine fit to run the board's session
# (CAN interface, real-time grants, CPU, kernel). Reads the CAN controller's settings over
# netlink through libsocketcan (Debian libsocketcan-dev), so it is built only where the
# SocketCAN backend is.
if(TARGET llrr_hal_socketcan)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LIBSOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
  add_library(llrr_target_check STATIC target_check.cpp)
  target_include_directories(llrr_target_check PUBLIC ${LLRR_ROOT})
  target_link_libraries(llrr_target_check
    PUBLIC llrr_firmware
    PRIVATE llrr_hal_socketcan PkgConfig::LIBSOCKETCAN llrr_warnings)
endif()
