// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "sim/dynamics/rigid_model.h"
#include "sim/yaml/config_reader.h"
#include "hal/robot_hardware.h"
#include "sim/files/atomic_file.h"
#include "sim/drive/friction.h"
#include "hal/plant/plant_hardware.h"
#include "host_tools/plot/plot.h"
#include "firmware/app/session_core.h"
