# The layering of the project, checked: include graph and library graph against layers.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)

# Every project library a target links, directly or through others (PUBLIC, PRIVATE and
# INTERFACE alike: a static library's private dependencies are linked into its users too).
# llrr_warnings is a compile policy, not a layer.
function(llrr_link_closure target out)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(libs ${t} ${prop})
      if(NOT libs)
        continue()
      endif()
      foreach(lib IN LISTS libs)
        if(lib MATCHES "^\\$<LINK_ONLY:([^>]+)>$")
          set(lib ${CMAKE_MATCH_1})
        endif()
        if(lib MATCHES "^llrr" AND TARGET ${lib} AND NOT lib STREQUAL "llrr_warnings" AND NOT lib IN_LIST seen)
          list(APPEND seen ${lib})
          list(APPEND todo ${lib})
        endif()
      endforeach()
    endforeach()
  endwhile()
  list(SORT seen)
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()

set(_graph "")
foreach(_t IN LISTS LLRR_LAYER_TARGETS)
  if(NOT TARGET ${_t})
    continue()
  endif()
  llrr_link_closure(${_t} _deps)
  list(JOIN _deps " " _deps)
  string(APPEND _graph "link ${_t} ${_deps}\n")
  get_target_property(_srcs ${_t} SOURCES)
  get_target_property(_dir ${_t} SOURCE_DIR)
  set(_rel "")
  if(_srcs)
    foreach(_s IN LISTS _srcs)
      cmake_path(ABSOLUTE_PATH _s BASE_DIRECTORY ${_dir} NORMALIZE OUTPUT_VARIABLE _abs)
      file(RELATIVE_PATH _r ${LLRR_ROOT} ${_abs})
      list(APPEND _rel ${_r})
    endforeach()
    list(JOIN _rel " " _rel)
    string(APPEND _graph "sources ${_t} ${_rel}\n")
  endif()
endforeach()
set(_graph_file ${CMAKE_CURRENT_BINARY_DIR}/library_graph.txt)
file(WRITE ${_graph_file} "${_graph}")

# The project as it is: no violation.
add_test(NAME layering_include_graph
         COMMAND ${CMAKE_COMMAND} -DTREE=${LLRR_ROOT} -DTARGETS=${_graph_file}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
# The checker against a tree made to break every rule once (bad_tree/, with its own library
# graph): it must report exactly the violations listed in bad_tree/expected.txt, so a rule
# that stopped catching anything, or one that started catching allowed includes, fails here.
add_test(NAME layering_checker_catches_bad_tree
         COMMAND ${CMAKE_COMMAND} -DTREE=${CMAKE_CURRENT_SOURCE_DIR}/bad_tree
                 -DTARGETS=${CMAKE_CURRENT_SOURCE_DIR}/bad_tree/library_graph.txt
                 -DEXPECT=${CMAKE_CURRENT_SOURCE_DIR}/bad_tree/expected.txt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering_include_graph layering_checker_catches_bad_tree PROPERTIES LABELS layering)
