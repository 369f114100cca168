add_executable(llrr-canload main.cpp)
target_link_libraries(llrr-canload PRIVATE llrr_can_protocol llrr_cli nlohmann_json::nlohmann_json llrr_warnings)
