// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "hal/types.h"
#include "sim/yaml/config_reader.h"
#include "sim/plant/plant.h"
