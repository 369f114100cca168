# llrr-report: a session's plots and HTML page, made on a PC (the robot's controller never plots).
add_library(llrr_report STATIC session_report_page.cpp)
target_include_directories(llrr_report PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_report PUBLIC llrr_plot llrr_files PRIVATE nlohmann_json::nlohmann_json llrr_warnings)

add_executable(llrr-report main.cpp)
target_link_libraries(llrr-report PRIVATE llrr_report llrr_cli llrr_warnings)
