// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "sim/params/robot_params.h"
#include "sim/plant/plant.h"
