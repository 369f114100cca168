# llrr_sim: the plant (dynamics, drives, RK4) and the shared configuration reader.
file(GLOB_RECURSE _sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(llrr_sim STATIC ${_sim_sources})
target_include_directories(llrr_sim PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_sim PUBLIC Eigen3::Eigen yaml-cpp PRIVATE llrr_warnings)
