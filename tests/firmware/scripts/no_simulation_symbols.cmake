# cmake -DNM=nm -DCLEAN=<binary that must not have them> -DCONTROL=<binary that has them> -P this
# Fails when CLEAN defines or uses a symbol of the simulation, or when CONTROL lacks one of
# the patterns (a pattern that matches nothing proves nothing).
set(_patterns
  "llrr::hal::PlantHardware::"        # the plant backend (llrr_hal_plant)
  "llrr::sim::Plant::"                # the simulated limb (llrr_sim's plant)
  "llrr::sim::load_world"             # the simulated world
  "llrr::firmware::parse_injection"   # --inject
  "llrr::firmware::parse_patient_torque"  # --patient-torque
  "llrr::firmware::plant_truth"       # the plant's ground truth
  "llrr::firmware::run_session\\("    # the simulation's session (SessionOptions, test hooks)
  "llrr::firmware::run_report_tool")  # the plotter spawn
foreach(_var NM CLEAN CONTROL)
  if(NOT ${_var})
    message(FATAL_ERROR "${_var} not given")
  endif()
endforeach()
function(_symbols binary out)
  execute_process(COMMAND ${NM} -C ${binary} RESULT_VARIABLE _rc OUTPUT_VARIABLE _text ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0 OR _text STREQUAL "")
    message(FATAL_ERROR "${NM} -C ${binary} failed (${_rc}): ${_err}")
  endif()
  set(${out} "${_text}" PARENT_SCOPE)
endfunction()
_symbols(${CLEAN} _clean)
_symbols(${CONTROL} _control)
set(_failed FALSE)
foreach(_p ${_patterns})
  string(REGEX MATCH "[^\n]*${_p}[^\n]*" _hit "${_clean}")
  if(_hit)
    message(SEND_ERROR "${CLEAN} has a simulation symbol (${_p}): ${_hit}")
    set(_failed TRUE)
  endif()
  string(REGEX MATCH "${_p}" _seen "${_control}")
  if(NOT _seen)
    message(SEND_ERROR "pattern ${_p} not found in ${CONTROL}: it would not detect anything")
    set(_failed TRUE)
  endif()
endforeach()
if(NOT _failed)
  list(LENGTH _patterns _n)
  message(STATUS "${CLEAN}: none of ${_n} simulation patterns; each found in ${CONTROL}")
endif()
