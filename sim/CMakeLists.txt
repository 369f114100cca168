# llrr_files: atomic output files (sim/files/), the one helper every tool and the firmware
# share for what they write; no physics, so the plotting library can link it alone.
add_library(llrr_files STATIC ${CMAKE_CURRENT_SOURCE_DIR}/files/atomic_file.cpp)
target_include_directories(llrr_files PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_files PRIVATE llrr_warnings)

# llrr_sim: the plant (dynamics, drives, RK4) and the shared configuration reader.
file(GLOB_RECURSE _sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER _sim_sources EXCLUDE REGEX "/(files|cli)/")
add_library(llrr_sim STATIC ${_sim_sources})
target_include_directories(llrr_sim PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_sim PUBLIC Eigen3::Eigen yaml-cpp llrr_files PRIVATE llrr_warnings)
add_subdirectory(cli)
