# llrr-controller: the robot program. The session core (llrr_session) on the SocketCAN
# backend and nothing else: it must not link the plant (llrr_hal_plant), the simulation
# extension or the fault injection (llrr_session_sim); tests/firmware/controller.cmake
# checks the binary for their symbols.
# --sessions-dir's folder per session (its own library, so its test links it alone).
add_library(llrr_session_dir STATIC session_dir.cpp)
target_include_directories(llrr_session_dir PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_session_dir PRIVATE llrr_warnings)
add_executable(llrr-controller main.cpp)
target_link_libraries(llrr-controller PRIVATE llrr_session_cli llrr_session llrr_target_check llrr_session_dir llrr_cli
                      llrr_warnings)
