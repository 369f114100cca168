# llrr_hal: interfaces and plain data only (header-only).
add_library(llrr_hal INTERFACE)
target_include_directories(llrr_hal INTERFACE ${LLRR_ROOT})

# Backends and the drive protocol: one library per folder, each with its own CMakeLists.txt.
foreach(_dir plant can_protocol socketcan)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
