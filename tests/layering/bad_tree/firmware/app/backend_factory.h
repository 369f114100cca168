// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "hal/plant/plant_hardware.h"
#include "firmware/config/board_config.h"
#include "host_tools/drive_emu/emulated_drives.h"
