# Host tools: the plotting helper, the scenario library and the llrr-sim command itself.
llrr_add_test(NAME llrr_plot_tests SOURCES plot_test.cpp LIBS llrr_plot LABELS host_tools)

llrr_add_test(NAME llrr_scenario_tests SOURCES scenario_test.cpp independent_model.cpp
              LIBS llrr_sim LABELS host_tools sim)

# Drives the built binary through popen, so it must exist before the tests run.
llrr_add_test(NAME llrr_sim_cli_tests
              SOURCES cli_dynamics_test.cpp cli_run_test.cpp cli_errors_test.cpp cli_outputs_test.cpp
                      cli_step_cap_test.cpp cli_support.cpp
                      independent_model.cpp
              LIBS llrr_sim nlohmann_json::nlohmann_json llrr_test_run_command LABELS host_tools TIMEOUT 600)
add_dependencies(llrr_sim_cli_tests llrr-sim)
if(TARGET llrr-drive-emu)
  add_dependencies(llrr_sim_cli_tests llrr-drive-emu)
endif()

# The number syntax every command line shares (cli/).
llrr_add_test(NAME llrr_cli_number_tests SOURCES number_text_test.cpp LIBS llrr_cli LABELS host_tools)

# llrr-faultcampaign: its draws and judge, and the tool run as users run it (a 200-session
# campaign on the shipped board).
llrr_add_test(NAME faultcampaign_plan_tests SOURCES faultcampaign_plan_test.cpp
              LIBS llrr_faultcampaign llrr_session_sim nlohmann_json::nlohmann_json LABELS host_tools safety)

# llrr-report: the page from summary.json, and the tool on a real session folder.
llrr_add_test(NAME llrr_report_tests SOURCES report_test.cpp
              LIBS llrr_report nlohmann_json::nlohmann_json llrr_test_run_command LABELS host_tools)
add_dependencies(llrr_report_tests llrr-report llrr-firmware)
