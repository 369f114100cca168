# The plant backend and the firmware runtime pieces (clocks, loop statistics, telemetry ring,
# board file, injection specs). Fast unit tests, no closed loop.
llrr_add_test(NAME test_hal_plant SOURCES test_plant_hardware.cpp test_plant_watchdog.cpp LIBS llrr_hal_plant LABELS hal)
llrr_add_test(NAME test_runtime SOURCES test_runtime.cpp LIBS llrr_session_sim LABELS hal runtime)
llrr_add_test(NAME test_hal_plant_world SOURCES test_plant_world.cpp LIBS llrr_hal_plant LABELS hal)
llrr_add_test(NAME test_hal_plant_world_noalloc SOURCES test_plant_world_noalloc.cpp
              LIBS llrr_hal_plant llrr_test_allocation_counter LABELS hal)
llrr_add_test(NAME test_can_bus_classes SOURCES test_can_bus_classes.cpp
              LIBS llrr_hal_socketcan llrr_session_sim nlohmann_json::nlohmann_json LABELS hal socketcan)
llrr_add_test(NAME test_angle_counts SOURCES test_angle_counts.cpp LIBS llrr_session llrr_hal_plant LABELS hal unit)
