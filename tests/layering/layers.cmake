# The project's layers: which folders (or single files) form each, what each may include, and
# which libraries each library may link. Read by check_layering.cmake (the include graph and
# the link graph) and by CMakeLists.txt here (which targets to record). The table in
# sim/README.md and firmware/README.md ("Layers") says the same in words.
#
# A source file belongs to the layer with the longest matching path: a path ending in "/" is
# a folder (and everything below it), any other path one file. A file under sim/, hal/,
# firmware/ or host_tools/ that matches no path is itself a violation: a new folder has to
# be given its layer here.

set(LLRR_LAYERS model files cli plant hal hal_plant firmware plant_backend firmware_app
    firmware_app_sim controller drive_emu host_tools)

# What sim/, hal/ and firmware/ share: the YAML reader, the robot's parameters, rigid-body
# dynamics and kinematics, anthropometry (llrr_model). A leaf.
set(LLRR_LAYER_model_PATHS sim/yaml/ sim/params/ sim/dynamics/ sim/anthropometry/)
set(LLRR_LAYER_model_MAY model)
# Atomic output files (llrr_files) and command-line parsing (llrr_cli): leaves.
set(LLRR_LAYER_files_PATHS sim/files/)
set(LLRR_LAYER_files_MAY files)
set(LLRR_LAYER_cli_PATHS sim/cli/)
set(LLRR_LAYER_cli_MAY cli)
# The simulated plant (llrr_sim).
set(LLRR_LAYER_plant_PATHS sim/plant/ sim/drive/ sim/patient/ sim/world/ sim/scenarios/)
set(LLRR_LAYER_plant_MAY plant model files)
# The hardware interfaces, the drive protocol, the SocketCAN backend: a leaf above the model.
set(LLRR_LAYER_hal_PATHS hal/)
set(LLRR_LAYER_hal_MAY hal model)
# The in-process plant backend: the one part of hal/ that includes the plant.
set(LLRR_LAYER_hal_plant_PATHS hal/plant/)
set(LLRR_LAYER_hal_plant_MAY hal_plant hal plant model)
# The firmware library (llrr_firmware) and the firmware's programs other than llrr-firmware's
# session: never the plant, never host_tools/, never firmware/app/.
set(LLRR_LAYER_firmware_PATHS firmware/)
set(LLRR_LAYER_firmware_MAY firmware hal model files cli)
# Board file -> the simulated plant, shared by llrr-firmware and llrr-drive-emu
# (llrr_plant_backend).
set(LLRR_LAYER_plant_backend_PATHS firmware/plant_backend/)
set(LLRR_LAYER_plant_backend_MAY plant_backend firmware hal hal_plant plant model files cli)
# The session core (llrr_session) and the command line both programs share (llrr_session_cli):
# backend-agnostic, never the simulation add-on, the plant backend or the plant.
set(LLRR_LAYER_firmware_app_PATHS firmware/app/)
set(LLRR_LAYER_firmware_app_MAY firmware_app firmware hal model files cli)
# The simulation add-on of firmware/app/: the files of it that may include hal/plant/ and the
# plant. Listed one by one; a new add-on file or folder goes here.
set(LLRR_LAYER_firmware_app_sim_PATHS
    firmware/app/backend_factory.h firmware/app/backend_factory.cpp
    firmware/app/plant_truth.cpp
    firmware/app/injection.h firmware/app/injection.cpp
    firmware/app/report_tool.h firmware/app/report_tool.cpp
    firmware/app/session.h firmware/app/session_sim.cpp
    firmware/app/main.cpp)
set(LLRR_LAYER_firmware_app_sim_MAY
    firmware_app_sim firmware_app plant_backend firmware hal hal_plant plant model files cli)
# llrr-controller, the robot program: the session core alone.
set(LLRR_LAYER_controller_PATHS firmware/controller/)
set(LLRR_LAYER_controller_MAY controller firmware_app firmware hal model files cli)
# llrr-drive-emu: the drives and the plant on a CAN bus; the plant built as llrr-firmware's
# is (plant_backend), never firmware/app/.
set(LLRR_LAYER_drive_emu_PATHS host_tools/drive_emu/)
set(LLRR_LAYER_drive_emu_MAY drive_emu plant_backend firmware hal hal_plant plant model files cli)
# The other host tools: on top, they may include every layer.
set(LLRR_LAYER_host_tools_PATHS host_tools/)
set(LLRR_LAYER_host_tools_MAY host_tools drive_emu controller firmware_app firmware_app_sim plant_backend firmware
    hal hal_plant plant model files cli)

# Libraries: the layer(s) their sources must lie in, the project libraries their link
# closure (everything they link, directly or not) may contain (_MAY) and must (_MUST). Targets absent from a build
# (llrr_hal_socketcan off Linux) are skipped.
set(LLRR_LAYER_TARGETS llrr_model llrr_files llrr_cli llrr_sim llrr_hal llrr_can_protocol
    llrr_hal_socketcan llrr_hal_plant llrr_firmware llrr_plant_backend llrr_session llrr_session_cli
    llrr_session_sim llrr-firmware llrr-controller llrr_target_check llrr_session_dir llrr_drive_emu llrr-drive-emu)
set(_no_plant llrr_hal llrr_can_protocol llrr_hal_socketcan llrr_model llrr_files llrr_cli)
set(LLRR_TARGET_llrr_model_LAYERS model)
set(LLRR_TARGET_llrr_model_MAY "")
set(LLRR_TARGET_llrr_files_LAYERS files)
set(LLRR_TARGET_llrr_files_MAY "")
set(LLRR_TARGET_llrr_cli_LAYERS cli)
set(LLRR_TARGET_llrr_cli_MAY "")
set(LLRR_TARGET_llrr_sim_LAYERS plant)
set(LLRR_TARGET_llrr_sim_MAY llrr_model llrr_files)
set(LLRR_TARGET_llrr_hal_LAYERS hal)
set(LLRR_TARGET_llrr_hal_MAY "")
set(LLRR_TARGET_llrr_can_protocol_LAYERS hal)
set(LLRR_TARGET_llrr_can_protocol_MAY llrr_hal llrr_model)
set(LLRR_TARGET_llrr_hal_socketcan_LAYERS hal)
set(LLRR_TARGET_llrr_hal_socketcan_MAY llrr_hal llrr_can_protocol llrr_model)
set(LLRR_TARGET_llrr_hal_plant_LAYERS hal_plant)
set(LLRR_TARGET_llrr_hal_plant_MAY llrr_hal llrr_sim llrr_model llrr_files)
set(LLRR_TARGET_llrr_firmware_LAYERS firmware)
set(LLRR_TARGET_llrr_firmware_MAY ${_no_plant})
set(LLRR_TARGET_llrr_plant_backend_LAYERS plant_backend)
set(LLRR_TARGET_llrr_plant_backend_MAY llrr_firmware llrr_hal_plant llrr_sim ${_no_plant})
# The session core and the robot program link no simulation; llrr-firmware's session does.
set(LLRR_TARGET_llrr_session_LAYERS firmware_app)
set(LLRR_TARGET_llrr_session_MAY llrr_firmware ${_no_plant})
set(LLRR_TARGET_llrr_session_cli_LAYERS firmware_app)
set(LLRR_TARGET_llrr_session_cli_MAY llrr_session llrr_firmware ${_no_plant})
set(LLRR_TARGET_llrr_session_sim_LAYERS firmware_app_sim)
set(LLRR_TARGET_llrr_session_sim_MAY llrr_session llrr_plant_backend llrr_firmware llrr_hal_plant llrr_sim ${_no_plant})
set(LLRR_TARGET_llrr-firmware_LAYERS firmware_app_sim)
set(LLRR_TARGET_llrr-firmware_MAY llrr_session_sim llrr_session_cli llrr_session llrr_plant_backend llrr_firmware
    llrr_hal_plant llrr_sim ${_no_plant})
set(LLRR_TARGET_llrr-controller_LAYERS controller)
set(LLRR_TARGET_llrr-controller_MAY llrr_session_cli llrr_session llrr_target_check llrr_session_dir llrr_firmware
    ${_no_plant})
set(LLRR_TARGET_llrr_session_dir_LAYERS controller)
set(LLRR_TARGET_llrr_session_dir_MAY "")
# The robot's target check (--check): firmware on the SocketCAN side, no simulation.
set(LLRR_TARGET_llrr_target_check_LAYERS firmware)
set(LLRR_TARGET_llrr_target_check_MAY llrr_firmware ${_no_plant})
set(LLRR_TARGET_llrr_drive_emu_LAYERS drive_emu)
set(LLRR_TARGET_llrr_drive_emu_MAY llrr_plant_backend llrr_firmware llrr_hal_plant llrr_sim ${_no_plant})
set(LLRR_TARGET_llrr-drive-emu_LAYERS drive_emu)
set(LLRR_TARGET_llrr-drive-emu_MAY llrr_drive_emu llrr_plant_backend llrr_firmware llrr_hal_plant llrr_sim
    ${_no_plant})
# What reads a YAML file or computes the model does it with the model library.
foreach(_t llrr_sim llrr_can_protocol llrr_hal_socketcan llrr_hal_plant llrr_firmware)
  set(LLRR_TARGET_${_t}_MUST llrr_model)
endforeach()
unset(_t)
unset(_no_plant)
