cmake_minimum_required(VERSION 3.25)
project(llrr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LLRR_WERROR "Treat warnings as errors" OFF)
option(LLRR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(LLRR_BUILD_BENCHMARKS "Build llrr_benchmarks" ON)
option(LLRR_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(LLRR_SANITIZE "Build with ASan+UBSan" OFF)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(Threads REQUIRED)

# One warning policy for every target of ours (not for third-party code).
add_library(llrr_warnings INTERFACE)
target_compile_options(llrr_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(LLRR_WERROR)
  target_compile_options(llrr_warnings INTERFACE -Werror)
endif()
if(LLRR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every target includes from the repository root: #include "sim/plant/plant.h".
set(LLRR_ROOT ${PROJECT_SOURCE_DIR})
# Executables land in one folder so tests and scripts find them.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(sim)
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(host_tools)


# The one core library every executable links: physics, HAL, controller, protocol.
add_library(llrr_core INTERFACE)
foreach(_lib llrr_sim llrr_hal llrr_hal_plant llrr_hal_socketcan llrr_can_protocol llrr_firmware)
  if(TARGET ${_lib})
    target_link_libraries(llrr_core INTERFACE ${_lib})
  endif()
endforeach()

if(LLRR_BUILD_TESTS OR LLRR_BUILD_BENCHMARKS OR LLRR_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()
