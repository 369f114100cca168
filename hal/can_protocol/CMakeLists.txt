# llrr_can_protocol: the drive protocol codec (real-time, pure) and its board configuration
# loader (not real-time). PROTOCOL.md documents the wire format.
add_library(llrr_can_protocol STATIC
  bus_load.cpp
  can_config.cpp
  drive_protocol.cpp
  sdo.cpp)
target_include_directories(llrr_can_protocol PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_can_protocol PUBLIC llrr_hal llrr_model PRIVATE llrr_warnings)
