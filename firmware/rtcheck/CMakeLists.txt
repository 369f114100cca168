# llrr-rtcheck: the loop's pacing with an empty cycle, on the target (README.md here).
add_executable(llrr-rtcheck main.cpp)
target_link_libraries(llrr-rtcheck PRIVATE llrr_firmware llrr_cli nlohmann_json::nlohmann_json llrr_warnings)
