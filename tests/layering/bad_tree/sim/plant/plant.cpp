// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "sim/plant/plant.h"
#include "sim/dynamics/spd_solve.h"
#include "sim/files/atomic_file.h"
#include "hal/types.h"
