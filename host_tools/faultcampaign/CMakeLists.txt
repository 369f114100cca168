# llrr-faultcampaign: randomized fault sessions of llrr-firmware, judged by the plant's truth.
add_library(llrr_faultcampaign STATIC campaign.cpp campaign_plan.cpp process_pool.cpp session_check.cpp)
target_include_directories(llrr_faultcampaign PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_faultcampaign PUBLIC llrr_firmware llrr_sim llrr_plot llrr_files
                      PRIVATE nlohmann_json::nlohmann_json llrr_warnings)

add_executable(llrr-faultcampaign main.cpp)
target_link_libraries(llrr-faultcampaign PRIVATE llrr_faultcampaign llrr_cli llrr_warnings)
add_dependencies(llrr-faultcampaign llrr-firmware)
