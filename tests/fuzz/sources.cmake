# The code under fuzz, compiled into each fuzzer directly so it gets the fuzzer's coverage
# instrumentation and sanitizers (used by CMakeLists.txt and by run_bounded.cmake).
# LLRR_FUZZ_SOURCES_<target>: the sources of one target.
set(LLRR_FUZZ_TARGETS frame_decoder candump_parser board_loader robot_loader exercise_loader can_loader world_loader patient_loader)

set(_can_decoding
  hal/can_protocol/drive_protocol.cpp
  host_tools/candecode/candump_line.cpp
  host_tools/candecode/frame_signals.cpp)
set(LLRR_FUZZ_SOURCES_frame_decoder ${_can_decoding})
set(LLRR_FUZZ_SOURCES_candump_parser ${_can_decoding})

set(_config_reader
  sim/yaml/config_reader.cpp
  sim/yaml/config_text.cpp
  sim/yaml/number_syntax.cpp
  sim/yaml/strict_document.cpp)
set(LLRR_FUZZ_SOURCES_robot_loader ${_config_reader} sim/params/robot_params_yaml.cpp)
set(LLRR_FUZZ_SOURCES_world_loader ${_config_reader} sim/params/robot_params_yaml.cpp sim/world/world_yaml.cpp)
set(LLRR_FUZZ_SOURCES_can_loader ${_config_reader} hal/can_protocol/can_config.cpp)
set(LLRR_FUZZ_SOURCES_board_loader ${_config_reader}
  sim/params/robot_params_yaml.cpp
  firmware/config/board_config.cpp
  firmware/config/posture_check.cpp
  firmware/exercise/posture.cpp
  firmware/trajectory/soft_stop.cpp
  firmware/trajectory/quintic.cpp
  firmware/referencing/homing_config.cpp
  firmware/control/controller_config.cpp
  firmware/estimation/estimator_config.cpp
  hal/can_protocol/can_config.cpp
  hal/socketcan/socketcan_config.cpp)
# The profile loader's file also maps the profile onto a board (posture, the leg model).
set(LLRR_FUZZ_SOURCES_patient_loader ${LLRR_FUZZ_SOURCES_board_loader}
  firmware/config/patient_profile.cpp
  sim/anthropometry/leg_anthropometry.cpp)
set(LLRR_FUZZ_SOURCES_exercise_loader ${_config_reader}
  firmware/exercise/exercise.cpp
  firmware/exercise/builtin_exercises.cpp
  firmware/trajectory/periodic_spline.cpp)
# What the loader targets link besides their sources (system libraries, uninstrumented), and
# the project libraries the plain replay build (fuzz_ci.cmake) links instead of the sources.
foreach(_t board_loader robot_loader exercise_loader can_loader world_loader patient_loader)
  set(LLRR_FUZZ_LIBS_${_t} yaml-cpp)
endforeach()
set(LLRR_FUZZ_REPLAY_LIBS_frame_decoder llrr_candump)
set(LLRR_FUZZ_REPLAY_LIBS_candump_parser llrr_candump)
set(LLRR_FUZZ_REPLAY_LIBS_robot_loader llrr_sim)
set(LLRR_FUZZ_REPLAY_LIBS_world_loader llrr_sim)
set(LLRR_FUZZ_REPLAY_LIBS_can_loader llrr_can_protocol)
set(LLRR_FUZZ_REPLAY_LIBS_board_loader llrr_firmware llrr_hal_socketcan)
set(LLRR_FUZZ_REPLAY_LIBS_exercise_loader llrr_firmware)
set(LLRR_FUZZ_REPLAY_LIBS_patient_loader llrr_firmware llrr_hal_socketcan)

set(LLRR_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
