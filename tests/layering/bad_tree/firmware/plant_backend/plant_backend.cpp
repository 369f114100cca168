// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "sim/world/world_yaml.h"
#include "hal/plant/plant_hardware.h"
#include "firmware/app/session_core.h"
