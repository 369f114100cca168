# Four libraries, layered (sim/README.md, "Libraries"):
#   llrr_files  atomic output files; no physics, so the plotting library can link it alone
#   llrr_cli    command-line parsing (cli/CMakeLists.txt)
#   llrr_model  what the firmware, the HAL and the plant share: the YAML reader, the robot's
#               parameters, rigid-body dynamics and kinematics, anthropometry; links nothing
#               of the project
#   llrr_sim    the plant: drives, friction, RK4, end stops, patient torques, worlds, scenarios
add_library(llrr_files STATIC ${CMAKE_CURRENT_SOURCE_DIR}/files/atomic_file.cpp)
target_include_directories(llrr_files PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_files PRIVATE llrr_warnings)

# The model's folders; every other folder here but files/ and cli/ is the plant.
set(_model_dirs yaml params dynamics anthropometry)
set(_model_sources)
foreach(_dir IN LISTS _model_dirs)
  file(GLOB _dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/*.cpp)
  list(APPEND _model_sources ${_dir_sources})
endforeach()
add_library(llrr_model STATIC ${_model_sources})
target_include_directories(llrr_model PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_model PUBLIC Eigen3::Eigen yaml-cpp PRIVATE llrr_warnings)

file(GLOB_RECURSE _sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(JOIN _model_dirs "|" _model_regex)
list(FILTER _sim_sources EXCLUDE REGEX "/sim/(files|cli|${_model_regex})/")
add_library(llrr_sim STATIC ${_sim_sources})
target_include_directories(llrr_sim PUBLIC ${LLRR_ROOT})
target_link_libraries(llrr_sim PUBLIC llrr_model llrr_files PRIVATE llrr_warnings)
add_subdirectory(cli)
