// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "firmware/app/backend_factory.h"
#include "firmware/plant_backend/plant_backend.h"
#include "hal/plant/plant_hardware.h"
#include "sim/world/world.h"
