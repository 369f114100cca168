# llrr_candump: candump -L parsing and frame-to-signal naming (shared with tests and fuzzers).
add_library(llrr_candump STATIC candump_line.cpp frame_signals.cpp decode_log.cpp)
target_include_directories(llrr_candump PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_candump PUBLIC llrr_can_protocol PRIVATE nlohmann_json::nlohmann_json llrr_warnings)

add_executable(llrr-candecode main.cpp)
target_link_libraries(llrr-candecode PRIVATE llrr_candump llrr_cli llrr_warnings)
