# llrr-sim: `dynamics` (rigid-link terms as JSON) and `run` (the paper's scenarios -> CSV + PNG).
add_executable(llrr-sim main.cpp arguments.cpp dynamics_command.cpp run_command.cpp scenario_figure.cpp)
target_link_libraries(llrr-sim PRIVATE llrr_sim llrr_plot llrr_cli llrr_warnings)
