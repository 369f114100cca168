# llrr_plant_backend: board file -> the simulated plant (hal::PlantHardwareConfig), shared by
# llrr-firmware's plant backend and llrr-drive-emu. Above llrr_firmware and the plant; the
# firmware library never links it (firmware/README.md, "Layers").
add_library(llrr_plant_backend STATIC plant_backend.cpp)
target_include_directories(llrr_plant_backend PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_plant_backend PUBLIC llrr_firmware llrr_hal_plant PRIVATE llrr_cli llrr_warnings)
