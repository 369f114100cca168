# llrr_cli: what every command line of the project shares (llrr-firmware and the host tools):
# strict number parsing, CLI11 checks built on it, one mapping of CLI11's errors to a tool's
# exit code. Depends on CLI11 only, so firmware/app/ can use it without host_tools/;
# kept out of llrr_sim so that parsing a command line does not link the plant.
add_library(llrr_cli STATIC number_text.cpp checks.cpp)
target_include_directories(llrr_cli PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_cli PUBLIC CLI11::CLI11 PRIVATE llrr_warnings)
