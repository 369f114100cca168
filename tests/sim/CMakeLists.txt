# Plant library: rigid dynamics vs a generic formulation, drives, friction, parameters.
llrr_add_test(NAME test_sim
  SOURCES test_rigid_model.cpp test_leg_anthropometry.cpp test_friction.cpp test_plant.cpp test_robot_params_yaml.cpp
          test_world_yaml.cpp test_plant_environment.cpp test_patient_torques.cpp
  LIBS llrr_sim
  LABELS sim)
# Atomic output files against the kernel (fork + RLIMIT_FSIZE for a full disk): native only,
# under qemu-user the forked child with a file-size limit hangs.
llrr_add_test(NAME test_sim_files SOURCES test_atomic_file.cpp LIBS llrr_sim LABELS sim)
# Own binary: it links the counting operator new (tests/support).
llrr_add_test(NAME test_sim_noalloc
  SOURCES test_plant_noalloc.cpp
  LIBS llrr_sim llrr_test_allocation_counter
  LABELS sim)
# The strict configuration reader through the real loaders (board, robot, can, exercise).
llrr_add_test(NAME test_config_reader_strict
  SOURCES test_config_reader_strict.cpp
  LIBS llrr_firmware llrr_can_protocol llrr_sim
  LABELS sim)
