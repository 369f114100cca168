// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "hal/plant/plant_hardware.h"
#include "sim/world/world.h"
#include "sim/params/robot_params.h"
#include "firmware/loop/control_cycle.h"
