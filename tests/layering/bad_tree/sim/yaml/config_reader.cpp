// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "sim/yaml/config_reader.h"
#include "sim/params/robot_params.h"
#include "sim/files/atomic_file.h"
#include "hal/types.h"
