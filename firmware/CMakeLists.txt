# llrr_firmware: everything of the controller but its sessions and programs (app/, controller/),
# the board-to-plant mapping (plant_backend/) and the target check. It links the model
# (llrr_model), never the plant.
file(GLOB_RECURSE _fw_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER _fw_sources EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/(app|controller|package|plant_backend|target_check)/|/rtcheck/main\\.cpp$")
if(_fw_sources)
  add_library(llrr_firmware STATIC ${_fw_sources})
  target_include_directories(llrr_firmware PUBLIC ${LLRR_ROOT})
  target_link_libraries(llrr_firmware PUBLIC llrr_hal llrr_model llrr_files Threads::Threads PRIVATE llrr_warnings)
endif()
add_subdirectory(plant_backend)
add_subdirectory(rtcheck)
add_subdirectory(target_check)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
# The robot program needs the robot's backend, SocketCAN (Linux).
if(TARGET llrr_hal_socketcan)
  add_subdirectory(controller)
  # Its Debian package: install rules and CPack (firmware/package/README.md).
  add_subdirectory(package)
endif()
