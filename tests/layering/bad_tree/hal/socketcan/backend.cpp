// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "hal/can_protocol/codec.h"
#include "firmware/config/board_config.h"
#include "host_tools/drive_emu/fault_plan.h"
