# llrr_hal_plant: the in-process plant backend (hal::RobotHardware over sim::Plant).
add_library(llrr_hal_plant STATIC plant_hardware.cpp plant_sensors.cpp)
target_include_directories(llrr_hal_plant PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_hal_plant PUBLIC llrr_hal llrr_sim PRIVATE llrr_warnings)
