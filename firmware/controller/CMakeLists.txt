# llrr-controller: the robot program. The session core (llrr_session) on the SocketCAN
# backend and nothing else: it must not link the plant (llrr_hal_plant), the simulation
# extension or the fault injection (llrr_session_sim); tests/firmware/controller.cmake
# checks the binary for their symbols.
add_executable(llrr-controller main.cpp session_dir.cpp)
target_link_libraries(llrr-controller PRIVATE llrr_session_cli llrr_session llrr_target_check llrr_cli llrr_warnings)
